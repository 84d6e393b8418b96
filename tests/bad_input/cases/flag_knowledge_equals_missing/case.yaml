argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge=nothing.yaml
exit: 2
message: nothing\.yaml
