argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --recipes
- recipes.yaml
- --recipe
- r10
- --json
exit: 2
message: r10 expands to 1,024 target actions, more than 1,000
