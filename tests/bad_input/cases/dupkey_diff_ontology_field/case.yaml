argv:
- ontology
- diff
- mine.yaml
exit: 2
message: 'mine\.yaml:4:5: invalid YAML: duplicate key ''name'' \(first at line 3\)'
