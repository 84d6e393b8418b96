argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- on(plate, table);;push(plate)
- -q
exit: 2
message: --goal
