argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:1:10: version: ''one'' is not supported'
