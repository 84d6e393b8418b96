argv:
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*at least 3 distinct points'
