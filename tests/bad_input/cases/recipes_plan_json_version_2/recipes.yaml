version: 2
recipes: {}
