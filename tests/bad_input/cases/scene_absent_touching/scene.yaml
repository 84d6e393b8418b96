objects: [table, a, b]
supports: [table]
relations: ['a on table', 'b on a']
absent: [b]
