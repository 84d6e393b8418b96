# IPC-2000 Blocksworld (track 1) probBLOCKS-4-2, converted from probBLOCKS-4-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-4-2"
objects: [table, b, d, c, a]
supports: [table]
relations:
  - "b on table"
  - "c on b"
  - "d on table"
  - "a on table"
goal: "on(a, b), on(b, c), on(c, d)"
