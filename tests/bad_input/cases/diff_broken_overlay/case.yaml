argv:
- ontology
- diff
- mine.yaml
exit: 2
message: 'mine\.yaml:3:5: actions\[0\]\.structure_pree: unknown field.*did you mean ''structure_pre'''
