argv:
- validate
- '{examples}/cut_cucumber.yaml'
- plan.txt
- --knowledge-file
- rules.yaml
exit: 2
message: 'rules\.yaml:1:10: version: 2 is not supported'
