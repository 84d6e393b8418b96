argv:
- --limit
- yaml=lots
- plan
- scene.yaml
- -q
exit: 2
message: 'argument --limit: yaml: expected a whole number'
