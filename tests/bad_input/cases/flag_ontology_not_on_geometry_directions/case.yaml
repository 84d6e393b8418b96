argv:
- geometry
- directions
- a.ply
- b.ply
- --ontology
- mine.yaml
exit: 2
message: 'unrecognized arguments: --ontology mine\.yaml'
