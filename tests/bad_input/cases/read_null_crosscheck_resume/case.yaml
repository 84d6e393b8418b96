argv:
- crosscheck
- '{examples}/board_onto_plate.yaml'
- --resume
- /dev/null
- --scheduler
- none
exit: 2
message: /dev/null.*(is a device)
