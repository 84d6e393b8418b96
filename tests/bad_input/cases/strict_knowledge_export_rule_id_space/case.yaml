argv:
- pddl
- export
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -o
- out
exit: 2
message: invalid rule id 'my rule'
