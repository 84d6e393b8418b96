argv:
- validate
- '{examples}/cut_cucumber.yaml'
- plan.txt
- --knowledge-file
- rules.yaml
exit: 2
message: 'actions\[0\]: ''cut\\n'' has leading or trailing space'
