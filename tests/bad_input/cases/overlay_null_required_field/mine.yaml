actions:
  - id: push
    number: null
