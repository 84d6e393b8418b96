rules:
  - id: r
    actions: []
    kind: [x]
