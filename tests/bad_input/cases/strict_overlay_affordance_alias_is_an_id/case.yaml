argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- red_apple
- --ontology
- mine.yaml
exit: 2
message: alias 'take_down' is already the id of 'take_down'
