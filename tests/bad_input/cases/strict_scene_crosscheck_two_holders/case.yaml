argv:
- crosscheck
- scene.yaml
- --goal
- on(a, jar)
- --scheduler
- none
- --planners
- none
exit: 2
message: 'scene\.yaml:.*contains\.jar: ''sauce'' is contained in ''bottle'' and in ''jar'''
