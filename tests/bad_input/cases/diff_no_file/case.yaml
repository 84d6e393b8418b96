argv:
- ontology
- diff
exit: 2
message: the following arguments are required
