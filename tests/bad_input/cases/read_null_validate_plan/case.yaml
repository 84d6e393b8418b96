argv:
- validate
- '{examples}/board_onto_plate.yaml'
- /dev/null
exit: 2
message: /dev/null.*(is a device)
