argv:
- plan
- scene.yaml
- --goal
- push(a)
- -q
exit: 2
message: scene\.yaml.*binary file|not a UTF-8
