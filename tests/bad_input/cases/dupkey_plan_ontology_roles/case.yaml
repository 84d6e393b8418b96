argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'mine\.yaml:3:\d+: invalid YAML: duplicate key ''main'' \(first at line 3, column \d+\)'
