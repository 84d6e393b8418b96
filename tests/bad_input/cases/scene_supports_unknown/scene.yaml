objects: [table, a]
supports: [floor]
relations: ['a on table']
