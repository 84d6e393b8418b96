argv:
- validate
- '{examples}/cut_cucumber.yaml'
- plan.txt
- --knowledge=rules.yaml
exit: 2
message: 'rules\.yaml:3:5: rule r: actions: unknown action ''cutt'' \(did you mean ''cut''\?\)'
