argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- on(plate, plate)
- -q
exit: 2
message: '--goal: ''on\(plate, plate\)'' names the same object twice'
