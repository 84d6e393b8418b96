argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- red_apple
- --secondary
- red_apple
exit: 2
message: '--secondary: ''red_apple'' is also main'
