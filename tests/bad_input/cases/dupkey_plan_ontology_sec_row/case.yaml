argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'mine\.yaml:5:7: invalid YAML: duplicate key ''hand-main'''
