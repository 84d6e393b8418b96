argv:
- scene
- check
- scene.yaml
exit: 2
message: 'scene\.yaml:.*supports\[0\]: invalid object name'
