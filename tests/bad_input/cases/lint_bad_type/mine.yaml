actions:
  - id: push
    type: hand
