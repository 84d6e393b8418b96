argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --weight
- heavy
exit: 2
message: '--weight: invalid float value'
