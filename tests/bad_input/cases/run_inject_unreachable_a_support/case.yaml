argv:
- run
- '{examples}/board_onto_plate.yaml'
- --inject
- unreachable:table
exit: 2
message: '--inject: unreachable:table: ''table'' is a support'
