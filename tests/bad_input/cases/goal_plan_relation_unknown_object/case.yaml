argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- on(cup, table)
- -q
exit: 2
message: '--goal: unknown object ''cup'''
