argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- red_apple
- --ontology
- mine.yaml
exit: 2
message: 'role ''primary'' is bound as \{rests_on: primary\}, to its own object'
