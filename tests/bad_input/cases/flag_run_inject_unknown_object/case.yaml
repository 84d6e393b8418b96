argv:
- run
- '{examples}/board_onto_plate.yaml'
- --inject
- drop:unicorn
exit: 2
message: '--inject: unknown object ''unicorn'''
