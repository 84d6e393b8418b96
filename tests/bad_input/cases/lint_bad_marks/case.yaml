argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:3:21: .*expected 3 marks'
