# IPC-2000 Blocksworld (track 1) probBLOCKS-9-1, converted from probBLOCKS-9-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-9-1"
objects: [table, h, g, i, c, d, b, e, a, f]
supports: [table]
relations:
  - "a on table"
  - "h on a"
  - "g on h"
  - "i on g"
  - "c on i"
  - "d on c"
  - "b on d"
  - "e on b"
  - "f on e"
goal: "on(d, i), on(i, a), on(a, b), on(b, h), on(h, g), on(g, f), on(f, e), on(e, c)"
