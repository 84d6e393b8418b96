objects: [table, a]
supports: [table]
relations: ['a on table']
sem: [[0, T], [T, 1]]
