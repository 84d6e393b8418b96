argv:
- geometry
- directions
- /dev/zero
- b.ply
exit: 2
message: /dev/zero.*(unknown point cloud type)
