argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'mine\.yaml:1:10: version: ''one'' is not supported'
