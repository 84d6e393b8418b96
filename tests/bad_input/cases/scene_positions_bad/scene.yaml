objects: [table, a]
supports: [table]
relations: ['a on table']
positions: {a: [1, 2]}
