argv:
- plan
- scene.yaml
- --goal
- push(a)
- -q
exit: 2
message: scene\.yaml.*not a UTF-8 text file
