argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: 'rules\.yaml:1:8: a knowledge file must be a mapping with a ''rules'' list'
