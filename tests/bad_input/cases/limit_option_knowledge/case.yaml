argv:
- --limit
- yaml=100
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: larger than the limit .*set SECPLAN_MAX_YAML_BYTES to raise it, or pass --limit yaml=SIZE
