argv:
- geometry
- directions
- a.ply
- b.ply
- --radius
- '-1'
exit: 2
message: --radius
