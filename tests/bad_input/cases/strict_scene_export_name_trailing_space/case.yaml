argv:
- pddl
- export
- scene.yaml
- --goal
- on(a, jar)
- -o
- out
exit: 2
message: scene\.yaml:.*invalid object name 'a '
