argv:
- ontology
- lint
- mine.yaml
exit: 1
message: alias 'take_down' is already the id of 'take_down'
