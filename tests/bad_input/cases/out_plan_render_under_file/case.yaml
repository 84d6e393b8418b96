argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --render
- input.txt/x.svg
- -q
exit: 2
message: input\.txt/x.*is a file
