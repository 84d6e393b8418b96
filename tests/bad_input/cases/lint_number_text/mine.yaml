actions:
  - id: push
    number: one
