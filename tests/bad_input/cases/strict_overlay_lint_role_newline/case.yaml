argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:3:\d+: .*is not a name'
