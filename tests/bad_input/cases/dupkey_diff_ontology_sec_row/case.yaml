argv:
- ontology
- diff
- mine.yaml
exit: 2
message: 'mine\.yaml:5:7: invalid YAML: duplicate key ''hand-main'''
