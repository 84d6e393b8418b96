argv:
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*1000000000 points'
