argv:
- --limit
- yaml=0
- plan
- scene.yaml
- -q
exit: 2
message: 'argument --limit: yaml: must be positive'
