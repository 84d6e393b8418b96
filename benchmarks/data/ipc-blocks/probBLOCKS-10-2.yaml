# IPC-2000 Blocksworld (track 1) probBLOCKS-10-2, converted from probBLOCKS-10-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-10-2"
objects: [table, b, g, e, d, f, h, i, a, c, j]
supports: [table]
relations:
  - "a on table"
  - "b on a"
  - "g on b"
  - "e on g"
  - "d on e"
  - "f on d"
  - "h on f"
  - "i on h"
  - "j on i"
  - "c on table"
goal: "on(b, e), on(e, i), on(i, g), on(g, h), on(h, c), on(c, a), on(a, f), on(f, j), on(j, d)"
