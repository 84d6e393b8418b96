argv:
- pddl
- export
- scene.yaml
- --goal
- on(a, jar)
- -o
- out
exit: 2
message: 'scene\.yaml:.*objects: invalid object name ''a\\n'''
