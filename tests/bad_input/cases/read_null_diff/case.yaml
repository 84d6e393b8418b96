argv:
- ontology
- diff
- /dev/null
exit: 2
message: /dev/null.*(is a device)
