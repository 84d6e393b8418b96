# IPC-2000 Blocksworld (track 1) probBLOCKS-4-1, converted from probBLOCKS-4-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-4-1"
objects: [table, a, c, d, b]
supports: [table]
relations:
  - "d on table"
  - "a on d"
  - "c on a"
  - "b on c"
goal: "on(d, c), on(c, a), on(a, b)"
