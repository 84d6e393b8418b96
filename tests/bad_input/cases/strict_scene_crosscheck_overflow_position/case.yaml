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
message: scene\.yaml:.*NaN or infinity
