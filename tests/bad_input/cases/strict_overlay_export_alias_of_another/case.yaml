argv:
- pddl
- export
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -o
- out
exit: 2
message: alias 'pick_and_place' is already the (name|alias) of 'put_on_top'
