argv:
- ontology
- lint
- mine.yaml
exit: 1
message: alias 'beside' is a relation name
