argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- /dev/null
- -q
exit: 2
message: /dev/null.*(is a device)
