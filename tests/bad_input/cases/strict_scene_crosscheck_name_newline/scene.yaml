objects: [table, "a\n"]
supports: [table]
relations: ['a on table']
