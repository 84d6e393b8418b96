argv:
- run
- scene.yaml
exit: 2
message: scene\.yaml.*objects
