argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
exit: 1
message: invalid at step
