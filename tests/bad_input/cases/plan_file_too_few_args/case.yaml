argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
exit: 2
message: 'plan step 1: put_on_top takes 2'
