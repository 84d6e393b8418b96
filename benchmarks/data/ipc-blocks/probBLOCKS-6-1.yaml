# IPC-2000 Blocksworld (track 1) probBLOCKS-6-1, converted from probBLOCKS-6-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-6-1"
objects: [table, f, d, c, e, b, a]
supports: [table]
relations:
  - "f on table"
  - "a on f"
  - "d on table"
  - "c on table"
  - "e on table"
  - "b on table"
goal: "on(e, f), on(f, c), on(c, b), on(b, a), on(a, d)"
