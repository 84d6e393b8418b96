argv:
- crosscheck
- scene.yaml
- --goal
- on(a, jar)
- --scheduler
- none
- --planners
- none
exit: 2
message: 'scene\.yaml:6:3: invalid YAML: duplicate key ''bottle'' \(first at line 5\)'
