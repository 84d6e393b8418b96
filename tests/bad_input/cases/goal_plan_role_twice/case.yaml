argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- put_on_top(cutting_board, main=plate)
- -q
exit: 2
message: '--goal: role ''main'' given twice'
