argv:
- affordance
- '{examples}/board_onto_plate.yaml'
- --main
- red_apple
- --primary
- red_apple
exit: 2
message: '--primary: ''red_apple'' is also main'
