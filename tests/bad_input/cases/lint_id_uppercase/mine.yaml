actions:
  - id: Push
