argv:
- perceive
- clouds
- --truth
- /dev/zero
exit: 2
message: '/dev/zero.*(--truth: is a device)'
