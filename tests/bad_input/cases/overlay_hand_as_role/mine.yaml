actions:
  - id: push
    roles: {main: arg, hand: arg}
