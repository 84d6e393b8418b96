objects: [table, a]
supports: [table]
relations: ['a on table']
sizes: [1, 2, 3]
