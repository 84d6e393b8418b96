argv:
- scene
- show
- '{examples}/board_onto_plate.yaml'
- --object
- banana
exit: 2
message: banana
