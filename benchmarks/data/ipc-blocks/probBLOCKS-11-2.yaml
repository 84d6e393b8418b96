# IPC-2000 Blocksworld (track 1) probBLOCKS-11-2, converted from probBLOCKS-11-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-11-2"
objects: [table, e, j, d, c, f, k, h, g, a, i, b]
supports: [table]
relations:
  - "g on table"
  - "e on g"
  - "i on e"
  - "a on table"
  - "j on a"
  - "d on j"
  - "c on d"
  - "f on c"
  - "k on f"
  - "h on k"
  - "b on h"
goal: "on(i, g), on(g, c), on(c, d), on(d, e), on(e, j), on(j, b), on(b, h), on(h, a), on(a, f), on(f, k)"
