argv:
- geometry
- directions
- a.ply
- b.ply
- --voxel
- big
exit: 2
message: --voxel
