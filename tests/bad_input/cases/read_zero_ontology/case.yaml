argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- /dev/zero
- -q
exit: 2
message: /dev/zero.*(is a device)
