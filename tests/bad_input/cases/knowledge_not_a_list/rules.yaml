rules: {a: 1}
