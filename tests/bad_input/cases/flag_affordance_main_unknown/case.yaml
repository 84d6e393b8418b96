argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- banana
exit: 2
message: banana
