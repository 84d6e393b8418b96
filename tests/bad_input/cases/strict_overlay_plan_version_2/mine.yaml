version: 2
actions: []
