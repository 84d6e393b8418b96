# IPC-2000 Blocksworld (track 1) probBLOCKS-12-1, converted from probBLOCKS-12-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-12-1"
objects: [table, e, l, a, b, f, i, h, g, d, j, k, c]
supports: [table]
relations:
  - "d on table"
  - "k on d"
  - "j on table"
  - "e on j"
  - "l on e"
  - "a on l"
  - "b on a"
  - "f on b"
  - "i on f"
  - "h on i"
  - "g on h"
  - "c on g"
goal: "on(j, c), on(c, e), on(e, k), on(k, h), on(h, a), on(a, f), on(f, l), on(l, g), on(g, b), on(b, i), on(i, d)"
