argv:
- --limit
- yaml=100
- ontology
- lint
- mine.yaml
exit: 2
message: larger than the limit .*set SECPLAN_MAX_YAML_BYTES to raise it, or pass --limit yaml=SIZE
