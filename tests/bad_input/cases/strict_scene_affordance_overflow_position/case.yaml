argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: scene\.yaml:.*NaN or infinity
