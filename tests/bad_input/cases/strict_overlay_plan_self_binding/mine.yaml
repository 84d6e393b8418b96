actions:
  - id: take_down
    roles:
      primary: {rests_on: primary}
