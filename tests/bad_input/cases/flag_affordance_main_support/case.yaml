argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- table
exit: 2
message: '--main: ''table'' is a support'
