argv:
- validate
- scene.yaml
- plan.txt
- --goal
- on(a, jar)
exit: 2
message: 'scene\.yaml:.*contains\.jar: ''sauce'' is contained in ''bottle'' and in ''jar'''
