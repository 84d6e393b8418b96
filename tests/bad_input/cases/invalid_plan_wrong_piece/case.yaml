argv:
- validate
- '{examples}/cut_cucumber.yaml'
- plan.txt
exit: 1
message: goal-cut cucumber knife cucumber_piece1
