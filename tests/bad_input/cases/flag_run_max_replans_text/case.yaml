argv:
- run
- '{examples}/board_onto_plate.yaml'
- --max-replans
- many
exit: 2
message: '--max-replans: invalid int value'
