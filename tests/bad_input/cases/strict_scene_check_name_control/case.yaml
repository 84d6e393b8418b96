argv:
- scene
- check
- scene.yaml
exit: 2
message: scene\.yaml:.*invalid object name
