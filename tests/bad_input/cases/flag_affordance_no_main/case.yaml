argv:
- affordance
- '{examples}/board_onto_plate.yaml'
exit: 2
message: 'required: --main'
