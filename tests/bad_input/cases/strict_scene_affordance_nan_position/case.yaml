argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: 'scene\.yaml:.*positions\.a: .*NaN or infinity'
