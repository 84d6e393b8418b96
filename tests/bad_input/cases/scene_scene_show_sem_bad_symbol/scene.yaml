objects: [table, a]
supports: [table]
sem: [[0, X], [X, 1]]
