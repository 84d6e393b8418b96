actions: []
