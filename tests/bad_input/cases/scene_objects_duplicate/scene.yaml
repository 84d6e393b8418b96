objects: [table, a, a]
supports: [table]
relations: ['a on table']
