# IPC-2000 Blocksworld (track 1) probBLOCKS-4-0, converted from probBLOCKS-4-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-4-0"
objects: [table, d, b, a, c]
supports: [table]
relations:
  - "d on table"
  - "b on table"
  - "a on table"
  - "c on table"
goal: "on(d, c), on(c, b), on(b, a)"
