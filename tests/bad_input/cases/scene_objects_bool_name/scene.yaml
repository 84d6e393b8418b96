objects: [table, yes]
supports: [table]
