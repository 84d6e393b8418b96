objects: [table, "a "]
supports: [table]
