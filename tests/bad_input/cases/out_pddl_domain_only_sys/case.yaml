argv:
- pddl
- export
- --domain-only
- -o
- /sys/secplan-out/x
exit: 2
message: /sys/secplan-out
