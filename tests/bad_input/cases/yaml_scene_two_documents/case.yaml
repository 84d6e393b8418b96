argv:
- plan
- scene.yaml
- --goal
- push(a)
- -q
exit: 2
message: scene\.yaml.*invalid YAML
