actions:
  - id: push
    name: A
    name: B
