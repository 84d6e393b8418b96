argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- under(plate, table)
- -q
exit: 2
message: '--goal: '
