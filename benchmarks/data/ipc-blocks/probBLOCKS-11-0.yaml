# IPC-2000 Blocksworld (track 1) probBLOCKS-11-0, converted from probBLOCKS-11-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-11-0"
objects: [table, f, a, k, h, g, e, d, i, c, j, b]
supports: [table]
relations:
  - "e on table"
  - "c on e"
  - "d on table"
  - "j on d"
  - "i on table"
  - "f on i"
  - "a on f"
  - "k on a"
  - "h on k"
  - "g on h"
  - "b on g"
goal: "on(a, j), on(j, d), on(d, b), on(b, h), on(h, k), on(k, i), on(i, f), on(f, e), on(e, g), on(g, c)"
