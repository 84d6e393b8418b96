argv:
- validate
- '{examples}/board_onto_plate.yaml'
- /dev/zero
exit: 2
message: /dev/zero.*(is a device)
