argv:
- pddl
- export
- /dev/null
- -o
- out
exit: 2
message: /dev/null.*(is a device)
