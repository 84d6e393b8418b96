actions:
  - id: push
    sec: {hand-main: N Q N}
