argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- put_on_top(cutting_board, seconday=plate)
- -q
exit: 2
message: '--goal: put_on_top has no argument role ''seconday'''
