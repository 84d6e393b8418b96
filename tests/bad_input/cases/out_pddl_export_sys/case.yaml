argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- -o
- /sys/secplan-out/x
exit: 2
message: /sys/secplan-out
