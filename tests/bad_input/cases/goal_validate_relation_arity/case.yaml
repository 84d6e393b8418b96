argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
- --goal
- on(plate)
exit: 2
message: '--goal: on takes 2'
