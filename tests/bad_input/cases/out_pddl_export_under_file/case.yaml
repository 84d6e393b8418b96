argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- -o
- input.txt/x
exit: 2
message: input\.txt/x.*is a file
