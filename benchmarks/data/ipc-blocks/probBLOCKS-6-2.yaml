# IPC-2000 Blocksworld (track 1) probBLOCKS-6-2, converted from probBLOCKS-6-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-6-2"
objects: [table, e, f, b, d, c, a]
supports: [table]
relations:
  - "c on table"
  - "e on c"
  - "f on e"
  - "b on f"
  - "d on b"
  - "a on d"
goal: "on(e, f), on(f, a), on(a, b), on(b, c), on(c, d)"
