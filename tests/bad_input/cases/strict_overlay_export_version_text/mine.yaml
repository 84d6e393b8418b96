version: one
actions: []
