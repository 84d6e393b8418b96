actions:
  - id: push
    name: A
  - id: push
    name: B
