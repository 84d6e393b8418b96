argv:
- plan
- scene.yaml
- --goal
- push(a)
- -q
exit: 2
message: 'scene\.yaml.*:1:\d+: invalid YAML: recursive alias'
