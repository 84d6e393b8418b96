argv:
- validate
- '{examples}/cut_cucumber.yaml'
- plan.txt
- --knowledge-file
- rules.yaml
exit: 2
message: invalid rule id 'my rule'
