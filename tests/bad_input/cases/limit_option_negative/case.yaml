argv:
- --limit
- pixels=-5
- plan
- scene.yaml
- -q
exit: 2
message: 'argument --limit: image: must be positive'
