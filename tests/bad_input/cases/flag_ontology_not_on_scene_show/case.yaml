argv:
- scene
- show
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
exit: 2
message: 'unrecognized arguments: --ontology mine\.yaml'
