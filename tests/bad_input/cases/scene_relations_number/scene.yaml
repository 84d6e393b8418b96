objects: [table, a]
supports: [table]
relations: [3]
