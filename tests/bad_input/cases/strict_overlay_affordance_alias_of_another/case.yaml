argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- red_apple
- --ontology
- mine.yaml
exit: 2
message: alias 'pick_and_place' is already the (name|alias) of 'put_on_top'
