argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:1:1: .*(unknown field ''nothing''|missing field ''actions'')'
