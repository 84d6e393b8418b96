argv:
- geometry
- directions
- a.pcd
- b.ply
exit: 2
message: 'a\.(ply|pcd): .*the ASCII body holds .* bytes, more than'
