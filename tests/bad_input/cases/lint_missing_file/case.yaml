argv:
- ontology
- lint
- nothing.yaml
exit: 2
message: 'nothing\.yaml: no such file'
