argv:
- suite
- generate
- --n
- '1'
- -o
- out
- --ontology
- mine.yaml
exit: 2
message: 'unrecognized arguments: --ontology mine\.yaml'
