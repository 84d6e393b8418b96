argv:
- ontology
- schema
- scenes
- --print
exit: 2
message: 'argument kind: invalid choice: ''scenes'''
