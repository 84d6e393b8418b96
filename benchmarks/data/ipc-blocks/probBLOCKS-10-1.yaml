# IPC-2000 Blocksworld (track 1) probBLOCKS-10-1, converted from probBLOCKS-10-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-10-1"
objects: [table, d, a, j, i, e, g, h, b, f, c]
supports: [table]
relations:
  - "h on table"
  - "d on h"
  - "f on d"
  - "b on table"
  - "a on b"
  - "j on a"
  - "i on j"
  - "e on i"
  - "g on e"
  - "c on g"
goal: "on(c, b), on(b, d), on(d, f), on(f, i), on(i, a), on(a, e), on(e, h), on(h, g), on(g, j)"
