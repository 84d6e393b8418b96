objects: [table, a]
supports: [table]
sem: [[5, T], [T, 1]]
