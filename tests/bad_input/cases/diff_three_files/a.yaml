actions:
  - id: push
    name: Shove
