argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: 'scene\.yaml.*relations\[0\]: unknown object ''b'''
