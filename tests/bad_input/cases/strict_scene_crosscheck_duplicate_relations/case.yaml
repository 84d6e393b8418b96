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
message: 'scene\.yaml:4:1: invalid YAML: duplicate key ''relations'' \(first at line 3\)'
