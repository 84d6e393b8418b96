argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
exit: 1
message: lacks the 'goal-' prefix
