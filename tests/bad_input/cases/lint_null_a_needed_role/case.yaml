argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:\d+:\d+: put_on_top: args names undeclared role ''secondary'''
