# IPC-2000 Blocksworld (track 1) probBLOCKS-16-1, converted from probBLOCKS-16-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-16-1"
objects: [table, k, c, d, b, i, n, p, j, m, l, g, e, a, o, h, f]
supports: [table]
relations:
  - "g on table"
  - "o on g"
  - "e on table"
  - "h on e"
  - "a on table"
  - "k on a"
  - "c on k"
  - "d on c"
  - "b on d"
  - "i on b"
  - "n on i"
  - "p on n"
  - "j on p"
  - "m on j"
  - "l on m"
  - "f on l"
goal: "on(d, b), on(b, p), on(p, f), on(f, g), on(g, k), on(k, i), on(i, l), on(l, j), on(j, h), on(h, a), on(a, n), on(n, e), on(e, m), on(m, c), on(c, o)"
