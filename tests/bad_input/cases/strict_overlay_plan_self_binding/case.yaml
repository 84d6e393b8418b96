argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'role ''primary'' is bound as \{rests_on: primary\}, to its own object'
