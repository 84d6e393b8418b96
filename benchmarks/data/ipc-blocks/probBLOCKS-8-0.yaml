# IPC-2000 Blocksworld (track 1) probBLOCKS-8-0, converted from probBLOCKS-8-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-8-0"
objects: [table, h, g, f, e, c, b, d, a]
supports: [table]
relations:
  - "f on table"
  - "h on f"
  - "d on h"
  - "e on table"
  - "g on e"
  - "a on g"
  - "c on table"
  - "b on table"
goal: "on(d, f), on(f, e), on(e, h), on(h, c), on(c, a), on(a, g), on(g, b)"
