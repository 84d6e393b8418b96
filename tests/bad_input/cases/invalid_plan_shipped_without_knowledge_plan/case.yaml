argv:
- validate
- '{examples}/cut_cucumber.yaml'
- '{examples}/cut_cucumber.plan'
- --knowledge
exit: 1
message: invalid at step 1
