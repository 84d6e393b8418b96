argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --recipes
- recipes.yaml
- --recipe
- r60
- --json
exit: 2
message: r60 expands to 1,152,921,504,606,846,976 target actions
