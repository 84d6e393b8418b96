argv:
- scene
- show
- scene.yaml
exit: 2
message: 'scene\.yaml:.*sizes\.a: .*never negative'
