argv:
- plan
- nothing.yaml
exit: 2
message: nothing\.yaml
