argv:
- ontology
- diff
- nothing.yaml
exit: 2
message: 'nothing\.yaml: no such file'
