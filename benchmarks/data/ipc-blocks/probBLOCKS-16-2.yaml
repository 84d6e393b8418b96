# IPC-2000 Blocksworld (track 1) probBLOCKS-16-2, converted from probBLOCKS-16-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-16-2"
objects: [table, k, i, g, n, p, a, d, m, c, b, h, f, o, j, l, e]
supports: [table]
relations:
  - "o on table"
  - "l on o"
  - "j on table"
  - "k on j"
  - "i on k"
  - "g on i"
  - "n on g"
  - "p on n"
  - "a on p"
  - "d on a"
  - "m on d"
  - "c on m"
  - "b on c"
  - "h on b"
  - "f on h"
  - "e on f"
goal: "on(i, d), on(d, h), on(h, f), on(f, b), on(b, k), on(k, j), on(j, g), on(g, e), on(e, c), on(c, l), on(l, m), on(m, n), on(n, a), on(a, p), on(p, o)"
