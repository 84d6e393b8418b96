argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- put_on_top(cutting_board, plate, table)
- -q
exit: 2
message: '--goal: put_on_top takes 2'
