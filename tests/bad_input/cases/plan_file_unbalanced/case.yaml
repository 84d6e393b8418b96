argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
exit: 2
message: plan\.txt:1
