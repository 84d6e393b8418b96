# IPC-2000 Blocksworld (track 1) probBLOCKS-15-1, converted from probBLOCKS-15-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-15-1"
objects: [table, j, b, k, a, d, h, e, n, c, f, l, m, i, o, g]
supports: [table]
relations:
  - "m on table"
  - "o on m"
  - "i on table"
  - "j on i"
  - "b on j"
  - "k on b"
  - "a on k"
  - "d on a"
  - "h on d"
  - "e on h"
  - "n on e"
  - "c on n"
  - "f on c"
  - "l on f"
  - "g on l"
goal: "on(d, g), on(g, f), on(f, k), on(k, j), on(j, e), on(e, m), on(m, a), on(a, b), on(b, c), on(c, n), on(n, o), on(o, i), on(i, l), on(l, h)"
