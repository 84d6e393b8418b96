argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: alias 'take_down' is already the id of 'take_down'
