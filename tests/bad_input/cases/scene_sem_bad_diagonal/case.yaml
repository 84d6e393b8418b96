argv:
- plan
- scene.yaml
- --goal
- on(a, table)
- -q
exit: 2
message: scene\.yaml.*sem\[0\]\[0\]
