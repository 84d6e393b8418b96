argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --render
- /proc/secplan/x.svg
- -q
exit: 2
message: /proc/secplan
