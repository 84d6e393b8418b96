argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- push(table)
- -q
exit: 2
message: '--goal: ''table'' is a support'
