argv:
- run
- '{examples}/board_onto_plate.yaml'
- --goal
- put_on_top(board, plate)
exit: 2
message: '--goal: unknown object ''board'''
