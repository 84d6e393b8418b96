argv:
- ontology
- lint
- mine.yaml
exit: 2
message: mine\.yaml.*binary file|not a UTF-8
