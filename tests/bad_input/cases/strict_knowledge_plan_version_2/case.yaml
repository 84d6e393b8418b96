argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: 'rules\.yaml:1:10: version: 2 is not supported'
