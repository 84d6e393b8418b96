# IPC-2000 Blocksworld (track 1) probBLOCKS-6-0, converted from probBLOCKS-6-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-6-0"
objects: [table, e, a, b, c, f, d]
supports: [table]
relations:
  - "b on table"
  - "e on b"
  - "f on e"
  - "c on table"
  - "a on c"
  - "d on a"
goal: "on(c, b), on(b, a), on(a, e), on(e, f), on(f, d)"
