objects: [table, a]
supports: [table]
relations: ['a on table']
positions: {b: [1, 2, 3]}
