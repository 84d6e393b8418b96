argv:
- validate
- '{examples}/cut_cucumber.yaml'
- '{examples}/board_onto_plate.plan'
exit: 2
message: 'board_onto_plate\.plan: plan step 1: unknown object ''red_apple'''
