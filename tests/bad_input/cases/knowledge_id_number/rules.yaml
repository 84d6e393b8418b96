rules:
  - id: 3
    actions: [cut]
    kind: [x]
