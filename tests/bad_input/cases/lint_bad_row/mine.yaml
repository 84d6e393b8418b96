actions:
  - id: push
    sec: {hand-main: N X N, main-main_support: T T T}
