rules:
  - id: r
    actions: [cut]
    kind: knife
    kind: fork
