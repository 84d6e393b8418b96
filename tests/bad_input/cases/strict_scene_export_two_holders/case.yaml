argv:
- pddl
- export
- scene.yaml
- --goal
- on(a, jar)
- -o
- out
exit: 2
message: 'scene\.yaml:.*contains\.jar: ''sauce'' is contained in ''bottle'' and in ''jar'''
