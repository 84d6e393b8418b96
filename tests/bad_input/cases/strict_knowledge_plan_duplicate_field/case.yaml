argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: 'rules\.yaml:5:5: invalid YAML: duplicate key ''kind'''
