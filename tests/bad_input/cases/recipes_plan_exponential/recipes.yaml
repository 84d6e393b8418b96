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
  r11:
    steps:
      - r10
      - r10
  r12:
    steps:
      - r11
      - r11
  r13:
    steps:
      - r12
      - r12
  r14:
    steps:
      - r13
      - r13
  r15:
    steps:
      - r14
      - r14
  r16:
    steps:
      - r15
      - r15
  r17:
    steps:
      - r16
      - r16
  r18:
    steps:
      - r17
      - r17
  r19:
    steps:
      - r18
      - r18
  r20:
    steps:
      - r19
      - r19
  r21:
    steps:
      - r20
      - r20
  r22:
    steps:
      - r21
      - r21
  r23:
    steps:
      - r22
      - r22
  r24:
    steps:
      - r23
      - r23
  r25:
    steps:
      - r24
      - r24
  r26:
    steps:
      - r25
      - r25
  r27:
    steps:
      - r26
      - r26
  r28:
    steps:
      - r27
      - r27
  r29:
    steps:
      - r28
      - r28
  r30:
    steps:
      - r29
      - r29
  r31:
    steps:
      - r30
      - r30
  r32:
    steps:
      - r31
      - r31
  r33:
    steps:
      - r32
      - r32
  r34:
    steps:
      - r33
      - r33
  r35:
    steps:
      - r34
      - r34
  r36:
    steps:
      - r35
      - r35
  r37:
    steps:
      - r36
      - r36
  r38:
    steps:
      - r37
      - r37
  r39:
    steps:
      - r38
      - r38
  r40:
    steps:
      - r39
      - r39
  r41:
    steps:
      - r40
      - r40
  r42:
    steps:
      - r41
      - r41
  r43:
    steps:
      - r42
      - r42
  r44:
    steps:
      - r43
      - r43
  r45:
    steps:
      - r44
      - r44
  r46:
    steps:
      - r45
      - r45
  r47:
    steps:
      - r46
      - r46
  r48:
    steps:
      - r47
      - r47
  r49:
    steps:
      - r48
      - r48
  r50:
    steps:
      - r49
      - r49
  r51:
    steps:
      - r50
      - r50
  r52:
    steps:
      - r51
      - r51
  r53:
    steps:
      - r52
      - r52
  r54:
    steps:
      - r53
      - r53
  r55:
    steps:
      - r54
      - r54
  r56:
    steps:
      - r55
      - r55
  r57:
    steps:
      - r56
      - r56
  r58:
    steps:
      - r57
      - r57
  r59:
    steps:
      - r58
      - r58
  r60:
    steps:
      - r59
      - r59
