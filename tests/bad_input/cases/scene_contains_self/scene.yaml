objects: [table, jug]
supports: [table]
relations: ['jug on table']
contains: {jug: jug}
