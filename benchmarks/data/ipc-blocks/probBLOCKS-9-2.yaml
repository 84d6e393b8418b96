# IPC-2000 Blocksworld (track 1) probBLOCKS-9-2, converted from probBLOCKS-9-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-9-2"
objects: [table, b, i, c, e, d, a, g, f, h]
supports: [table]
relations:
  - "g on table"
  - "b on g"
  - "i on b"
  - "c on i"
  - "e on c"
  - "d on e"
  - "a on d"
  - "h on a"
  - "f on table"
goal: "on(f, g), on(g, h), on(h, d), on(d, i), on(i, e), on(e, b), on(b, c), on(c, a)"
