# IPC-2000 Blocksworld (track 1) probBLOCKS-7-2, converted from probBLOCKS-7-2.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-7-2"
objects: [table, e, g, c, d, f, a, b]
supports: [table]
relations:
  - "d on table"
  - "a on d"
  - "f on table"
  - "e on f"
  - "g on e"
  - "c on g"
  - "b on c"
goal: "on(e, b), on(b, f), on(f, d), on(d, a), on(a, c), on(c, g)"
