actions:
  - id: push
  - id: push
