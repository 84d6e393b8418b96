# IPC-2000 Blocksworld (track 1) probBLOCKS-7-0, converted from probBLOCKS-7-0.pddl by secplan.sec.blocksworld.
# Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c).
name: "probBLOCKS-7-0"
objects: [table, c, f, a, b, g, d, e]
supports: [table]
relations:
  - "d on table"
  - "c on d"
  - "f on c"
  - "a on f"
  - "b on a"
  - "g on b"
  - "e on g"
goal: "on(a, g), on(g, d), on(d, b), on(b, c), on(c, f), on(f, e)"
