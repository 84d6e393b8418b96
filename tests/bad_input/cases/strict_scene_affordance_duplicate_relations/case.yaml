argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: 'scene\.yaml:4:1: invalid YAML: duplicate key ''relations'' \(first at line 3\)'
