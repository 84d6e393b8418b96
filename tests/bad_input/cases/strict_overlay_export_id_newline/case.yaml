argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -o
- out
exit: 2
message: 'mine\.yaml:2:9: .*''push\\n'' is not a name'
