argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- red_apple
- --ontology
- mine.yaml
exit: 2
message: 'mine\.yaml:3:\d+: .*is not a name'
