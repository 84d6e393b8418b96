argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- red_apple
- --ontology
- mine.yaml
exit: 2
message: 'mine\.yaml:2:9: .*''push\\n'' is not a name'
