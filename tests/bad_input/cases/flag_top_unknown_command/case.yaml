argv:
- plann
- '{examples}/board_onto_plate.yaml'
exit: 2
message: 'invalid choice: ''plann'''
