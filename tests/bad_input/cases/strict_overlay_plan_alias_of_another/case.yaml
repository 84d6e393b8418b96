argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --ontology
- mine.yaml
- -q
exit: 2
message: alias 'pick_and_place' is already the (name|alias) of 'put_on_top'
