argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --goal
- under(plate, table)
- -o
- out
exit: 2
message: '--goal: '
