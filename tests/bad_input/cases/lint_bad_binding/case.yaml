argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:3:19: .*did you mean ''arg'''
