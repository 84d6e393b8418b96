argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: 'rules\.yaml:2:1: invalid YAML: duplicate key ''rules'''
