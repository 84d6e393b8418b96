argv:
- plan
- scene.yaml
- -q
exit: 2
message: scene\.yaml.*goal
