argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge
- --knowledge-file
- x.yaml
exit: 2
message: not allowed with
