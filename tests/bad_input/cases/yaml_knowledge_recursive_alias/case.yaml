argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: 'rules\.yaml.*:1:\d+: invalid YAML: recursive alias'
