argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -o
- out
exit: 2
message: 'mine\.yaml:3:\d+: .*is not a name'
