# IPC-2000 Blocksworld (track 1) probBLOCKS-15-0, converted from probBLOCKS-15-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-15-0"
objects: [table, a, c, l, d, j, h, k, o, n, g, i, f, b, m, e]
supports: [table]
relations:
  - "h on table"
  - "i on h"
  - "k on table"
  - "f on k"
  - "o on table"
  - "a on o"
  - "b on a"
  - "n on table"
  - "m on n"
  - "g on table"
  - "c on g"
  - "l on c"
  - "d on l"
  - "j on d"
  - "e on j"
goal: "on(g, o), on(o, h), on(h, k), on(k, m), on(m, f), on(f, e), on(e, a), on(a, b), on(b, l), on(l, j), on(j, d), on(d, n), on(n, i), on(i, c)"
