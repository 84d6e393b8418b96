argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --recipes
- recipes.yaml
- --recipe
- x
- -q
exit: 2
message: 'recipes\.yaml:1:10: version: 2 is not supported'
