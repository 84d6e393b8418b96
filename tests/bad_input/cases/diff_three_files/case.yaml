argv:
- ontology
- diff
- a.yaml
- a.yaml
- a.yaml
exit: 2
message: give \[BASE\] OVERLAY
