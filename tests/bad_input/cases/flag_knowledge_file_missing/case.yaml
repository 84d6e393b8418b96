argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- nothing.yaml
exit: 2
message: nothing\.yaml
