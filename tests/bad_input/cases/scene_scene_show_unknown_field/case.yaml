argv:
- scene
- show
- scene.yaml
exit: 2
message: scene\.yaml.*unknown field 'relation'.*did you mean 'relations'
