argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- rules.yaml
- -q
exit: 2
message: 'rules\.yaml:3:5: rule r: unknown field ''actons'' \(did you mean ''actions''\?\)'
