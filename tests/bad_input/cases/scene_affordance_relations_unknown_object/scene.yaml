objects: [table, a]
supports: [table]
relations: ['b on table']
