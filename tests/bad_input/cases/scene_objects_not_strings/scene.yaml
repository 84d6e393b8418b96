objects: [table, 3]
supports: [table]
