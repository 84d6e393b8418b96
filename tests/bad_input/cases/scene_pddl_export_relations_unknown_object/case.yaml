argv:
- pddl
- export
- scene.yaml
- -o
- out
exit: 2
message: 'scene\.yaml.*relations\[0\]: unknown object ''b'''
