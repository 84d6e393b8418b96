actions:
  - id: put_on_top
    roles: {secondary: null}
