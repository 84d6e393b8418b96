argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'mine\.yaml:3:\d+: actions\[0\]\.args\[1\]: expected a string'
