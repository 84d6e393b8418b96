argv:
- ontology
- diff
- mine.yaml
exit: 2
message: 'mine\.yaml:2:1: invalid YAML: duplicate key ''actions'''
