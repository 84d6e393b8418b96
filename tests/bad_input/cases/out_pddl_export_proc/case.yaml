argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- -o
- /proc/secplan/x
exit: 2
message: /proc/secplan
