argv:
- epf
- img.csv
- --ontology
- mine.yaml
exit: 2
message: 'unrecognized arguments: --ontology mine\.yaml'
