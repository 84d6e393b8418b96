argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goals
- x
exit: 2
message: 'unrecognized arguments: --goals'
