argv:
- run
- '{examples}/board_onto_plate.yaml'
- --record
- /sys/secplan-out/x
exit: 2
message: /sys/secplan-out
