actions: []
actions: []
