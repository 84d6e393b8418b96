argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- put_on_top(cutting_board
- -q
exit: 2
message: '--goal: cannot read'
