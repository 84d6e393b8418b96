argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --goal
- put_ontop(cutting_board, plate)
- -q
exit: 2
message: '--goal: unknown action ''put_ontop''.*did you mean'
