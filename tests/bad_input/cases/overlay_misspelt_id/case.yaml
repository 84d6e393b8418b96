argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'mine\.yaml:2:9: new action ''put_on_topp''.*did you mean ''put_on_top'''
