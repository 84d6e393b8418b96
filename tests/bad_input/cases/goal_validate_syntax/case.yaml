argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
- --goal
- put_on_top(cutting_board
exit: 2
message: '--goal: cannot read'
