argv:
- scene
- show
- scene.yaml
exit: 2
message: 'scene\.yaml:.*objects: invalid object name ''a\\n'''
