argv:
- scene
- check
- scene.yaml
exit: 2
message: 'scene\.yaml:6:3: invalid YAML: duplicate key ''a'''
