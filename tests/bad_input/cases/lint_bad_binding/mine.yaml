actions:
  - id: push
    roles: {main: agr, main_support: {rests_on: main}}
