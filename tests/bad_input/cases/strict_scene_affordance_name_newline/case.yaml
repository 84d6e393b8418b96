argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: 'scene\.yaml:.*objects: invalid object name ''a\\n'''
