argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
- --goal
- put_on_top(board, plate)
exit: 2
message: '--goal: unknown object ''board'''
