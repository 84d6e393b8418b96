objects: [table, bottle, jar, a]
supports: [table]
relations: ['bottle on table', 'jar on table', 'a on table']
relations: ['a on table']
