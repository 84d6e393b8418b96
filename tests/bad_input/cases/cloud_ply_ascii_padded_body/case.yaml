argv:
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*the ASCII body holds 120,\d+ bytes, more than its 3 rows can take'
