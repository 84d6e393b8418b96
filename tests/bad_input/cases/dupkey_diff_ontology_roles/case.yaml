argv:
- ontology
- diff
- mine.yaml
exit: 2
message: 'mine\.yaml:3:\d+: invalid YAML: duplicate key ''main'' \(first at line 3, column \d+\)'
