objects: [café]
