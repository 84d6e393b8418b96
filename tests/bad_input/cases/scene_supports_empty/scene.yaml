objects: [table, a]
supports: []
relations: ['a on table']
