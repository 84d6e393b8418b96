argv:
- scene
- check
- scene.yaml
exit: 2
message: 'scene\.yaml:.*sizes\.a: .*NaN or infinity'
