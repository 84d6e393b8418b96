argv:
- geometry
- directions
- a.xyz
- b.ply
exit: 2
message: 'a\.xyz: unknown point cloud type'
