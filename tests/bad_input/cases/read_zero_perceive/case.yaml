argv:
- perceive
- /dev/zero
exit: 2
message: /dev/zero.*(is a device, expected a point cloud file)
