argv:
- pddl
- export
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -o
- out
exit: 2
message: 'rules\.yaml:3:5: rule r: actions: unknown action ''cutt'' \(did you mean ''cut''\?\)'
