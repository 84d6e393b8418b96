argv:
- scene
- check
- scene.yaml
exit: 2
message: scene\.yaml:.*NaN or infinity
