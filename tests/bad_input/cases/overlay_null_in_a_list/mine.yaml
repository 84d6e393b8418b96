actions:
  - id: push
    args: [main, null]
