argv:
- pddl
- export
- scene.yaml
- --goal
- on(a, jar)
- -o
- out
exit: 2
message: 'scene\.yaml:.*positions\.a: .*NaN or infinity'
