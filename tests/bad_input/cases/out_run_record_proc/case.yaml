argv:
- run
- '{examples}/board_onto_plate.yaml'
- --record
- /proc/secplan/x
exit: 2
message: /proc/secplan
