recipes:
  r0:
    steps:
      - put_on_top(red_apple, table)
  r1:
    steps:
      - r0
      - r0
  r2:
    steps:
      - r1
      - r1
  r3:
    steps:
      - r2
      - r2
  r4:
    steps:
      - r3
      - r3
  r5:
    steps:
      - r4
      - r4
  r6:
    steps:
      - r5
      - r5
  r7:
    steps:
      - r6
      - r6
  r8:
    steps:
      - r7
      - r7
  r9:
    steps:
      - r8
      - r8
  r10:
    steps:
      - r9
      - r9
