argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -o
- out
exit: 2
message: 'role ''primary'' is bound as \{rests_on: primary\}, to its own object'
