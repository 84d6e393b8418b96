argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'role ''primary'' is bound as \{rests_on: primary\}, to its own object'
