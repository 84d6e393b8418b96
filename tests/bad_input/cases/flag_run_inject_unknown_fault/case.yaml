argv:
- run
- '{examples}/board_onto_plate.yaml'
- --inject
- explode
exit: 2
message: '--inject: unknown fault ''explode'''
