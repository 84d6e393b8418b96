argv:
- validate
- '{examples}/board_onto_plate.yaml'
- plan.txt
- --goal
- put_ontop(cutting_board, plate)
exit: 2
message: '--goal: unknown action ''put_ontop''.*did you mean'
