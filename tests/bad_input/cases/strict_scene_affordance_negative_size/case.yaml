argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: 'scene\.yaml:.*sizes\.a: .*never negative'
