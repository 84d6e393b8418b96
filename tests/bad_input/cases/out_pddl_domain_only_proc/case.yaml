argv:
- pddl
- export
- --domain-only
- -o
- /proc/secplan/x
exit: 2
message: /proc/secplan
