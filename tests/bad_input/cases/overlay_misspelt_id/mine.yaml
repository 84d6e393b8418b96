actions:
  - id: put_on_topp
    number: 23
