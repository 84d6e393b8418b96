argv:
- pddl
- export
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -o
- out
exit: 2
message: 'rules\.yaml:3:10: rules\[1\]\.id: duplicate rule id ''r'' \(first at rules\.yaml:2:10\)'
