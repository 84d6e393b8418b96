version: 2
rules: []
