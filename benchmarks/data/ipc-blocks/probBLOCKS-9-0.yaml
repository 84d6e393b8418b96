# IPC-2000 Blocksworld (track 1) probBLOCKS-9-0, converted from probBLOCKS-9-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-9-0"
objects: [table, h, d, i, a, e, g, b, f, c]
supports: [table]
relations:
  - "b on table"
  - "h on b"
  - "d on h"
  - "i on d"
  - "a on i"
  - "e on a"
  - "g on e"
  - "f on g"
  - "c on table"
goal: "on(g, d), on(d, b), on(b, c), on(c, a), on(a, i), on(i, f), on(f, e), on(e, h)"
