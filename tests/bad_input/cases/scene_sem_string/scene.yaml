objects: [table, a]
supports: [table]
sem: TTT
