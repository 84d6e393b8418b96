argv:
- pddl
- export
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -o
- out
exit: 2
message: 'rules\.yaml:5:5: invalid YAML: duplicate key ''kind'''
