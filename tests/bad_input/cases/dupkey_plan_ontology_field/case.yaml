argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'mine\.yaml:4:5: invalid YAML: duplicate key ''name'' \(first at line 3\)'
