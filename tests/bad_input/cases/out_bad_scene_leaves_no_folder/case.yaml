argv:
- pddl
- export
- scene.yaml
- -o
- out/deeper
exit: 2
message: scene\.yaml
