argv:
- run
- '{examples}/board_onto_plate.yaml'
- --inject
- push:table
exit: 2
message: '--inject: push:table: ''table'' is a support'
