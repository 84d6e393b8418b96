argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:4:9: duplicate id ''push'''
