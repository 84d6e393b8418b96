rules:
  - id: r
    actions: [cut]
