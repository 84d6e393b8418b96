argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --max-depth
- deep
exit: 2
message: '--max-depth: invalid int value: ''deep'''
