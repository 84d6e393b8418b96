argv:
- geometry
- directions
- a.pcd
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*1000000000 points'
