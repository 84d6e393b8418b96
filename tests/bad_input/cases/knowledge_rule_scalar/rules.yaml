rules: [3]
