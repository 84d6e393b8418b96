# IPC-2000 Blocksworld (track 1) probBLOCKS-11-1, converted from probBLOCKS-11-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-11-1"
objects: [table, b, c, e, a, h, k, i, g, d, f, j]
supports: [table]
relations:
  - "a on table"
  - "b on a"
  - "g on b"
  - "h on table"
  - "c on h"
  - "d on c"
  - "k on table"
  - "e on k"
  - "f on e"
  - "i on table"
  - "j on i"
goal: "on(b, d), on(d, j), on(j, k), on(k, h), on(h, a), on(a, c), on(c, f), on(f, g), on(g, i), on(i, e)"
