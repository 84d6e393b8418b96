argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --goal
- on(plate)
- -o
- out
exit: 2
message: '--goal: on takes 2'
