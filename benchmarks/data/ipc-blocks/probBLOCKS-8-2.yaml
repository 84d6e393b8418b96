# IPC-2000 Blocksworld (track 1) probBLOCKS-8-2, converted from probBLOCKS-8-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-8-2"
objects: [table, f, b, g, c, h, e, a, d]
supports: [table]
relations:
  - "g on table"
  - "f on g"
  - "b on f"
  - "d on b"
  - "c on table"
  - "h on table"
  - "e on table"
  - "a on table"
goal: "on(c, b), on(b, e), on(e, g), on(g, f), on(f, a), on(a, d), on(d, h)"
