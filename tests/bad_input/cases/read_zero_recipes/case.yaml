argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --recipes
- /dev/zero
- --recipe
- x
- -q
exit: 2
message: /dev/zero.*(is a device)
