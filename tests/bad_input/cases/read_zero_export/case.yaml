argv:
- pddl
- export
- /dev/zero
- -o
- out
exit: 2
message: /dev/zero.*(is a device)
