objects: 3
supports: [table]
