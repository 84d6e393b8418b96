argv:
- geometry
- directions
- a.ply
- b.ply
- --method
- magic
exit: 2
message: '--method: invalid choice'
