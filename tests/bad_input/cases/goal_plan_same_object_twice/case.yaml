argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- put_on_top(plate, plate)
- -q
exit: 2
message: '--goal: ''plate'' is both'
