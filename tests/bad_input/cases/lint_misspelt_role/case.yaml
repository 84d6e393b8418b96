argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:4:7: .*''mian'' \(did you mean ''main''\?\)'
