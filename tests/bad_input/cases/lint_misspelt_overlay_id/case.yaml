argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:2:9: new action ''put_on_topp''.*did you mean ''put_on_top'''
