rules:
  - id: r
    actons: [cut]
