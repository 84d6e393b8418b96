objects: [table, a]
supports: [table]
relation: ['a on table']
