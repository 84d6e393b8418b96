argv:
- --limit
- yaml
- plan
- scene.yaml
- -q
exit: 2
message: 'argument --limit: expected KIND=SIZE'
