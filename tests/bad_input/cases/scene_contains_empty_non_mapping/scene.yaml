objects: [table, a]
supports: [table]
relations: ['a on table']
contains: []
