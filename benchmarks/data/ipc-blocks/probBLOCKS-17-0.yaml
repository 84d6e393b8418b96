# IPC-2000 Blocksworld (track 1) probBLOCKS-17-0, converted from probBLOCKS-17-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-17-0"
objects: [table, c, d, e, f, b, i, j, a, n, o, k, m, p, h, g, l, q]
supports: [table]
relations:
  - "n on table"
  - "h on n"
  - "o on table"
  - "c on o"
  - "d on c"
  - "g on d"
  - "k on table"
  - "e on k"
  - "f on e"
  - "l on f"
  - "m on table"
  - "b on m"
  - "i on b"
  - "j on i"
  - "a on j"
  - "q on a"
  - "p on table"
goal: "on(q, n), on(n, l), on(l, o), on(o, j), on(j, h), on(h, c), on(c, e), on(e, m), on(m, p), on(p, a), on(a, g), on(g, b), on(b, i), on(i, k), on(k, f), on(f, d)"
