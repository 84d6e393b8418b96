argv:
- affordance
- /dev/zero
- --main
- a
exit: 2
message: /dev/zero.*(is a device)
