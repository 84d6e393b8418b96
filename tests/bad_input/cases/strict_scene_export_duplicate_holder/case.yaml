argv:
- pddl
- export
- scene.yaml
- --goal
- on(a, jar)
- -o
- out
exit: 2
message: 'scene\.yaml:6:3: invalid YAML: duplicate key ''bottle'' \(first at line 5\)'
