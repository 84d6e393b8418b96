argv:
- pddl
- export
- scene.yaml
- -o
- out
exit: 2
message: 'scene\.yaml.*sem\[0\]\[1\]: expected T, N or A'
