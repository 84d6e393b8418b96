objects: [table, a]
supports: [table]
relations: ['a under table']
