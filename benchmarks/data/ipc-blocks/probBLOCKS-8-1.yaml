# IPC-2000 Blocksworld (track 1) probBLOCKS-8-1, converted from probBLOCKS-8-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-8-1"
objects: [table, b, a, g, c, f, d, h, e]
supports: [table]
relations:
  - "g on table"
  - "b on g"
  - "a on b"
  - "h on a"
  - "c on table"
  - "e on c"
  - "f on table"
  - "d on table"
goal: "on(c, d), on(d, b), on(b, g), on(g, f), on(f, h), on(h, a), on(a, e)"
