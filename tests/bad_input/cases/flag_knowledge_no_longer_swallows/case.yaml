argv:
- validate
- '{examples}/cut_cucumber.yaml'
- --knowledge
- sas_plan
exit: 2
message: sas_plan
