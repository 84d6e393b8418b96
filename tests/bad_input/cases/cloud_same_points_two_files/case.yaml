argv:
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: 'b\.ply: the same cloud as a\.ply'
