argv:
- ontology
- diff
- /dev/zero
exit: 2
message: /dev/zero.*(is a device)
