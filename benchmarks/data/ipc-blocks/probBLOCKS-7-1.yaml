# IPC-2000 Blocksworld (track 1) probBLOCKS-7-1, converted from probBLOCKS-7-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-7-1"
objects: [table, e, b, d, f, g, c, a]
supports: [table]
relations:
  - "f on table"
  - "e on f"
  - "b on e"
  - "d on b"
  - "c on d"
  - "g on table"
  - "a on g"
goal: "on(a, e), on(e, b), on(b, f), on(f, g), on(g, c), on(c, d)"
