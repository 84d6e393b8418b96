objects: [table, a]
supports: ["table\n"]
relations: ['a on table']
