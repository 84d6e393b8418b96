argv:
- ontology
- list
- --ontology
- nothing.yaml
exit: 2
message: 'nothing\.yaml: no such file'
