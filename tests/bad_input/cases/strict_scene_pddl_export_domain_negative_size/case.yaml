argv:
- pddl
- export
- scene.yaml
- -o
- out
- --goal
- on(a, jar)
- --force
exit: 2
message: 'scene\.yaml:.*sizes\.a: .*never negative'
