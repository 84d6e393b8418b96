argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- -o
- input.txt
exit: 2
message: input\.txt.*not a folder
