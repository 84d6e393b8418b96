objects: [table, "a\x01"]
supports: [table]
