actions:
  - id: punch
    sec:
      hand-mian: N T N
      main-main_support: T T T
