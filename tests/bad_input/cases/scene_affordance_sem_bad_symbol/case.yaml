argv:
- affordance
- scene.yaml
- --main
- a
exit: 2
message: 'scene\.yaml.*sem\[0\]\[1\]: expected T, N or A'
