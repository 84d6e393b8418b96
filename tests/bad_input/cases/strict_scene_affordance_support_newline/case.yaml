argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: 'scene\.yaml:.*supports\[0\]: invalid object name'
