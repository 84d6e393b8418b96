argv:
- perceive
- clouds
- --truth
- /dev/null
exit: 2
message: '/dev/null.*(--truth: is a device)'
