# IPC-2000 Blocksworld (track 1) probBLOCKS-5-2, converted from probBLOCKS-5-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-5-2"
objects: [table, a, c, e, b, d]
supports: [table]
relations:
  - "b on table"
  - "a on b"
  - "c on a"
  - "e on c"
  - "d on e"
goal: "on(d, c), on(c, b), on(b, e), on(e, a)"
