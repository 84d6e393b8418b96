argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:2:\d+: on: the id is a relation name'
