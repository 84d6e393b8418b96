actions:
  - id: put_on_top
    roles: {main: arg, main: arg}
