actions:
  - id: push
    sec:
      hand-main: N T N
      hand-main: N N N
