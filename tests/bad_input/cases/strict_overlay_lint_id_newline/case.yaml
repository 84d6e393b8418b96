argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:2:9: .*''push\\n'' is not a name'
