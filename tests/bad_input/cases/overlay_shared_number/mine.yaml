actions:
  - id: push
    number: 1
