argv:
- run
- scene.yaml
- --goal
- on(a, jar)
exit: 2
message: 'scene\.yaml:.*sizes\.a: .*never negative'
