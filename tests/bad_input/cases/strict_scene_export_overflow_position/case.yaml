argv:
- pddl
- export
- scene.yaml
- --goal
- on(a, jar)
- -o
- out
exit: 2
message: scene\.yaml:.*NaN or infinity
