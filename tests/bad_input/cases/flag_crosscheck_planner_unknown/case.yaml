argv:
- crosscheck
- '{examples}/board_onto_plate.yaml'
- --planners
- fast-downwards
exit: 2
message: '--planners: unknown planner ''fast-downwards'''
