argv:
- --limit
- yaml=100
- plan
- scene.yaml
- -q
exit: 2
message: larger than the limit .*set SECPLAN_MAX_YAML_BYTES to raise it, or pass --limit yaml=SIZE
