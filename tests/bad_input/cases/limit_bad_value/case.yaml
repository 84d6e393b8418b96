argv:
- plan
- scene.yaml
- -q
exit: 2
message: 'SECPLAN_MAX_YAML_BYTES: expected a whole number'
env:
  SECPLAN_MAX_YAML_BYTES: lots
