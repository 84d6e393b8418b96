argv:
- pddl
- export
- -o
- out
exit: 2
message: 'SCENE: give a scene file'
