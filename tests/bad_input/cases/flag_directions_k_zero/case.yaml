argv:
- geometry
- directions
- a.ply
- b.ply
- --k
- '0'
exit: 2
message: --k
