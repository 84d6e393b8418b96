# IPC-2000 Blocksworld (track 1) probBLOCKS-10-0, converted from probBLOCKS-10-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-10-0"
objects: [table, d, a, h, g, b, j, e, i, f, c]
supports: [table]
relations:
  - "i on table"
  - "d on i"
  - "a on d"
  - "h on a"
  - "g on h"
  - "b on g"
  - "j on b"
  - "e on j"
  - "c on e"
  - "f on table"
goal: "on(d, c), on(c, f), on(f, j), on(j, e), on(e, h), on(h, b), on(b, a), on(a, g), on(g, i)"
