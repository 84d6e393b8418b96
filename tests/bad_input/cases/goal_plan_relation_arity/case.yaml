argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- on(plate)
- -q
exit: 2
message: '--goal: on takes 2'
