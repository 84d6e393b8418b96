argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -o
- out
exit: 2
message: 'mine\.yaml:1:10: version: 2 is not supported'
