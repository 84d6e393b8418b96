argv:
- perceive
- /dev/null
exit: 2
message: /dev/null.*(is a device, expected a point cloud file)
