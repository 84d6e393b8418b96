argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:3:13: .*expected a whole number, got nothing'
