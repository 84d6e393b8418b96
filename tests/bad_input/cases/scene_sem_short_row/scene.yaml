objects: [table, a]
supports: [table]
sem: [[0, T], [T]]
