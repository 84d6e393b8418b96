argv:
- scene
- check
- scene.yaml
exit: 2
message: scene\.yaml:.*'sauce' is contained twice
