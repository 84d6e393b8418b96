# IPC-2000 Blocksworld (track 1) probBLOCKS-13-0, converted from probBLOCKS-13-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-13-0"
objects: [table, l, h, e, a, j, c, d, f, g, k, m, i, b]
supports: [table]
relations:
  - "g on table"
  - "i on g"
  - "k on table"
  - "l on k"
  - "h on l"
  - "e on h"
  - "a on e"
  - "j on a"
  - "c on j"
  - "d on c"
  - "f on d"
  - "b on f"
  - "m on table"
goal: "on(g, i), on(i, c), on(c, d), on(d, f), on(f, a), on(a, m), on(m, h), on(h, e), on(e, l), on(l, j), on(j, b), on(b, k)"
