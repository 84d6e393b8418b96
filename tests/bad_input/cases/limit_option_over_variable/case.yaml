argv:
- --limit
- yaml=100
- plan
- scene.yaml
- -q
exit: 2
message: 'scene.yaml: .*larger than the limit of 100 bytes'
env:
  SECPLAN_MAX_YAML_BYTES: 1G
