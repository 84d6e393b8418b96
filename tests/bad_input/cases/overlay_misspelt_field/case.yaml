argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: 'mine\.yaml:3:5: actions\[0\]\.structure_pree: unknown field.*did you mean ''structure_pre'''
