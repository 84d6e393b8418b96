argv:
- ontology
- lint
- mine.yaml
exit: 1
message: 'mine\.yaml:3:11: .*''hand'' is not one of.*did you mean ''hand_only'''
