argv:
- crosscheck
- '{examples}/board_onto_plate.yaml'
- --resume
- /dev/zero
- --scheduler
- none
exit: 2
message: /dev/zero.*(is a device)
