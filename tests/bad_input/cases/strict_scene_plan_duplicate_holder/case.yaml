argv:
- plan
- scene.yaml
- --goal
- on(a, jar)
- -q
exit: 2
message: 'scene\.yaml:6:3: invalid YAML: duplicate key ''bottle'' \(first at line 5\)'
