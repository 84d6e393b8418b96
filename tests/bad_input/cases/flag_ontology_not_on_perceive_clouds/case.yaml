argv:
- perceive
- clouds
- --ontology
- mine.yaml
exit: 2
message: 'unrecognized arguments: --ontology mine\.yaml'
