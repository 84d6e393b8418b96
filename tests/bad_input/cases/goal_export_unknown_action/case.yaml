argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --goal
- put_ontop(cutting_board, plate)
- -o
- out
exit: 2
message: '--goal: unknown action ''put_ontop''.*did you mean'
