argv:
- validate
- '{examples}/board_onto_plate.yaml'
- nothing.plan
exit: 2
message: nothing\.plan
