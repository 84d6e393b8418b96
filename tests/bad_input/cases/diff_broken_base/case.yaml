argv:
- ontology
- diff
- base.yaml
- ok.yaml
exit: 2
message: base\.yaml:3:5
