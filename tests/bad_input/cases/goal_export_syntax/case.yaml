argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --goal
- put_on_top(cutting_board
- -o
- out
exit: 2
message: '--goal: cannot read'
