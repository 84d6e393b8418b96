# IPC-2000 Blocksworld (track 1) probBLOCKS-5-0, converted from probBLOCKS-5-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-5-0"
objects: [table, b, e, a, c, d]
supports: [table]
relations:
  - "a on table"
  - "b on a"
  - "e on b"
  - "c on e"
  - "d on table"
goal: "on(a, e), on(e, b), on(b, d), on(d, c)"
