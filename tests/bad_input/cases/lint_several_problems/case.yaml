argv:
- ontology
- lint
- mine.yaml
exit: 1
message: '(?s)3:5: .*structure_pree.*4:9: new action ''pull''.*5:5: .*typ.*3 problem'
