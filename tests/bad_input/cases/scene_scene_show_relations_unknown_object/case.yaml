argv:
- scene
- show
- scene.yaml
exit: 2
message: 'scene\.yaml.*relations\[0\]: unknown object ''b'''
