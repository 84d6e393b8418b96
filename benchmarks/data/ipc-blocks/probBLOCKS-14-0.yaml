# IPC-2000 Blocksworld (track 1) probBLOCKS-14-0, converted from probBLOCKS-14-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-14-0"
objects: [table, i, d, b, l, c, k, m, h, j, n, e, f, g, a]
supports: [table]
relations:
  - "n on table"
  - "i on n"
  - "d on i"
  - "g on d"
  - "e on table"
  - "b on e"
  - "l on b"
  - "c on l"
  - "k on c"
  - "m on k"
  - "h on m"
  - "j on h"
  - "a on j"
  - "f on table"
goal: "on(e, l), on(l, f), on(f, b), on(b, j), on(j, i), on(i, n), on(n, c), on(c, k), on(k, g), on(g, d), on(d, m), on(m, a), on(a, h)"
