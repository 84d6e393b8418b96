argv:
- geometry
- directions
- /dev/null
- b.ply
exit: 2
message: /dev/null.*(unknown point cloud type)
