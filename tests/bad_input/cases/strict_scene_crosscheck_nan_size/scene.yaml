objects: [table, bottle, jar, a]
supports: [table]
relations: ['bottle on table', 'jar on table', 'a on table']
sizes: {a: [.NaN, 1, 1]}
