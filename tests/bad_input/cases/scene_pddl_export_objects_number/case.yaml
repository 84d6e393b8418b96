argv:
- pddl
- export
- scene.yaml
- -o
- out
exit: 2
message: scene\.yaml.*objects
