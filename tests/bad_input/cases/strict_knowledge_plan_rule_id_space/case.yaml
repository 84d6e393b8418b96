argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: invalid rule id 'my rule'
