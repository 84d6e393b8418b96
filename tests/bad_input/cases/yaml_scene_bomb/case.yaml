argv:
- plan
- scene.yaml
- --goal
- push(a)
- -q
exit: 2
message: scene\.yaml.*expands to more than 1000000 nodes
