argv:
- geometry
- directions
- a.pcd
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*truncated'
