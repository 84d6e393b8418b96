objects: [table, 'a b']
supports: [table]
