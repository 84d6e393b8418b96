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
message: 'scene\.yaml:.*contains\.jar: ''sauce'' is contained in ''bottle'' and in ''jar'''
