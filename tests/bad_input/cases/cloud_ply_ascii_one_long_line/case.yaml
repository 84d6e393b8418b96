argv:
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*row 1 after the header is longer than 69,632 bytes'
