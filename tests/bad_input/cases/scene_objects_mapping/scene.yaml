objects: {a: 1}
supports: [table]
