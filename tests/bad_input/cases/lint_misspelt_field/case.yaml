argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:3:5: .*unknown field ''structure_pree'' \(did you mean ''structure_pre''\?\)'
