argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: scene\.yaml.*unknown field 'relation'.*did you mean 'relations'
