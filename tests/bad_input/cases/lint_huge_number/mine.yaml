actions:
  - id: push
    number: 100000000000000000000000
