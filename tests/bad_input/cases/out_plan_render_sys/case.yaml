argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --render
- /sys/secplan-out/x.svg
- -q
exit: 2
message: /sys/secplan-out
