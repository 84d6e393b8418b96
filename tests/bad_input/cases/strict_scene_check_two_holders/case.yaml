argv:
- scene
- check
- scene.yaml
exit: 2
message: 'scene\.yaml:.*contains\.jar: ''sauce'' is contained in ''bottle'' and in ''jar'''
