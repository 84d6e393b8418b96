argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:3:\d+: .*row of T, N, A'
