argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- /dev/null
- -q
exit: 2
message: /dev/null.*(is a device)
