argv:
- plan
- scene.yaml
- --goal
- on(a, table)
- -q
exit: 2
message: 'scene\.yaml.*supports\[0\]: unknown object ''floor'''
