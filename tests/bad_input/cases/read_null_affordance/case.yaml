argv:
- affordance
- /dev/null
- --main
- a
exit: 2
message: /dev/null.*(is a device)
