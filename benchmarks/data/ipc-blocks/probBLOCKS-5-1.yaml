# IPC-2000 Blocksworld (track 1) probBLOCKS-5-1, converted from probBLOCKS-5-1.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-5-1"
objects: [table, a, d, c, e, b]
supports: [table]
relations:
  - "d on table"
  - "a on d"
  - "b on a"
  - "c on table"
  - "e on table"
goal: "on(d, c), on(c, b), on(b, a), on(a, e)"
