argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -o
- out
exit: 2
message: alias 'beside' is a relation name
