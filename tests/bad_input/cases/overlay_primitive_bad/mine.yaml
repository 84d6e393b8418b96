actions:
  - id: push
    primitives: [move main]
