argv:
- plan
- scene.yaml
- --goal
- on(a, jar)
- -q
exit: 2
message: scene\.yaml:.*NaN or infinity
