argv:
- ontology
- lint
- mine.yaml
exit: 2
message: mine\.yaml.*is a folder
