rules:
  - id: r
    actions: [cutt]
    kind: [x]
