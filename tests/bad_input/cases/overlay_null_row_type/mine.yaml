actions:
  - id: push
    sec: {hand-main: 3}
