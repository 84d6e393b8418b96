argv:
- run
- '{examples}/board_onto_plate.yaml'
- --inject
- drop:table
exit: 2
message: '--inject: drop:table: ''table'' is a support'
