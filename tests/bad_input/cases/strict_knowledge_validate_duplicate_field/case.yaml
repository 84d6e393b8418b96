argv:
- validate
- '{examples}/cut_cucumber.yaml'
- plan.txt
- --knowledge-file
- rules.yaml
exit: 2
message: 'rules\.yaml:5:5: invalid YAML: duplicate key ''kind'''
