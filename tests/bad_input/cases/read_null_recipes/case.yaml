argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --recipes
- /dev/null
- --recipe
- x
- -q
exit: 2
message: /dev/null.*(is a device)
