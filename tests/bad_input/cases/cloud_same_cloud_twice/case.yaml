argv:
- geometry
- directions
- a.ply
- a.ply
exit: 2
message: 'a\.ply: the same cloud as a\.ply'
