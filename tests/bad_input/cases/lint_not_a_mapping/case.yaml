argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:1:1: an ontology file must be a mapping'
