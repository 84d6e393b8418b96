argv:
- plan
- scene.yaml
- --goal
- on(a, jar)
- -q
exit: 2
message: 'scene\.yaml:.*sizes\.a: .*never negative'
