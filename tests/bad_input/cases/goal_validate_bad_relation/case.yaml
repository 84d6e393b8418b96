argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
- --goal
- under(plate, table)
exit: 2
message: '--goal: '
