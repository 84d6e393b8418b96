# IPC-2000 Blocksworld (track 1) probBLOCKS-12-0, converted from probBLOCKS-12-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-12-0"
objects: [table, i, d, b, e, k, g, a, f, c, j, l, h]
supports: [table]
relations:
  - "f on table"
  - "l on f"
  - "c on table"
  - "i on c"
  - "d on i"
  - "b on d"
  - "e on b"
  - "k on e"
  - "g on k"
  - "a on g"
  - "h on a"
  - "j on table"
goal: "on(i, c), on(c, b), on(b, l), on(l, d), on(d, j), on(j, e), on(e, k), on(k, f), on(f, a), on(a, h), on(h, g)"
