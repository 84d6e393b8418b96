argv:
- run
- '{examples}/board_onto_plate.yaml'
- --record
- input.txt/x
exit: 2
message: input\.txt/x.*is a file
