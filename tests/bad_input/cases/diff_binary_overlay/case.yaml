argv:
- ontology
- diff
- mine.yaml
exit: 2
message: 'mine\.yaml: .*binary'
