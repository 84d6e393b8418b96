argv:
- scene
- check
- scene.yaml
exit: 2
message: 'scene\.yaml:.*positions\.a: .*NaN or infinity'
