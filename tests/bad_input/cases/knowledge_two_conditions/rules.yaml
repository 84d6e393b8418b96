rules:
  - id: r
    actions: [cut]
    kind: [x]
    rests_on_kind: [y]
