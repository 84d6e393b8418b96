argv:
- ontology
- show
- put_ontop
exit: 2
message: unknown action 'put_ontop'.*did you mean
