actions:
  - id: "push\n"
