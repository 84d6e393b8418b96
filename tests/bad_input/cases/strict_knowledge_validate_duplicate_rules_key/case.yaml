argv:
- validate
- '{examples}/cut_cucumber.yaml'
- plan.txt
- --knowledge-file
- rules.yaml
exit: 2
message: 'rules\.yaml:2:1: invalid YAML: duplicate key ''rules'''
