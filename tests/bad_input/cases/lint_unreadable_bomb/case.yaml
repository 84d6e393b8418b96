argv:
- ontology
- lint
- mine.yaml
exit: 2
message: mine\.yaml.*expands to more than 1000000 nodes
