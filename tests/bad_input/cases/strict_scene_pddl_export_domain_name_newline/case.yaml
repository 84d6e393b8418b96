argv:
- pddl
- export
- scene.yaml
- -o
- out
- --goal
- on(a, jar)
- --force
exit: 2
message: 'scene\.yaml:.*objects: invalid object name ''a\\n'''
