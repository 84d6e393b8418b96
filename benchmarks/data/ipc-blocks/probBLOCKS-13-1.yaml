# IPC-2000 Blocksworld (track 1) probBLOCKS-13-1, converted from probBLOCKS-13-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-13-1"
objects: [table, i, m, g, h, l, a, c, d, e, k, f, b, j]
supports: [table]
relations:
  - "k on table"
  - "b on k"
  - "f on table"
  - "i on f"
  - "m on i"
  - "g on m"
  - "h on g"
  - "l on h"
  - "a on l"
  - "c on a"
  - "d on c"
  - "e on d"
  - "j on e"
goal: "on(d, a), on(a, e), on(e, l), on(l, m), on(m, c), on(c, j), on(j, f), on(f, k), on(k, g), on(g, h), on(h, i), on(i, b)"
