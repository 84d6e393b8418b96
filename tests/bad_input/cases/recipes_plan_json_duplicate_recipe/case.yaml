argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --recipes
- recipes.yaml
- --recipe
- a
- --json
exit: 2
message: 'recipes\.yaml:4:3: invalid YAML: duplicate key ''a'''
