# IPC-2000 Blocksworld (track 1) probBLOCKS-14-1, converted from probBLOCKS-14-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-14-1"
objects: [table, k, a, f, l, d, b, m, e, j, n, h, i, c, g]
supports: [table]
relations:
  - "b on table"
  - "k on b"
  - "a on k"
  - "f on a"
  - "h on f"
  - "m on table"
  - "l on m"
  - "d on l"
  - "i on d"
  - "e on table"
  - "c on e"
  - "j on table"
  - "g on j"
  - "n on table"
goal: "on(j, d), on(d, b), on(b, h), on(h, m), on(m, k), on(k, f), on(f, g), on(g, a), on(a, i), on(i, e), on(e, l), on(l, n), on(n, c)"
