rules:
  - id: r
    actions: [cut]
    kind: {a: b}
