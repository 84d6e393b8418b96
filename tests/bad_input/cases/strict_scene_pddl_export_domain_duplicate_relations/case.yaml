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
message: 'scene\.yaml:4:1: invalid YAML: duplicate key ''relations'' \(first at line 3\)'
