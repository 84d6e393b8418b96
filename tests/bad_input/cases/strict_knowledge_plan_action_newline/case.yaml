argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: 'actions\[0\]: ''cut\\n'' has leading or trailing space'
