rules:
  - id: r
    actions: [cut]
    kind: [x]
    role: tol
