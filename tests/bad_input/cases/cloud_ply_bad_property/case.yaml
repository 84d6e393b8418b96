argv:
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*cannot read ''property quaternion x'''
