argv:
- run
- scene.yaml
- --goal
- on(a, jar)
exit: 2
message: 'scene\.yaml:.*objects: invalid object name ''a\\n'''
