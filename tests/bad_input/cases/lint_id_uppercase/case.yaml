argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:2:9: .*''Push'' is not a name'
