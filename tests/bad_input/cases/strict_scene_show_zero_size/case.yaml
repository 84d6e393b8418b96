argv:
- scene
- show
- scene.yaml
exit: 2
message: 'scene\.yaml:.*sizes\.a: .*not zero along every axis'
