argv:
- plan
- '{examples}/cut_cucumber.yaml'
- --knowledge-file
- /dev/zero
- -q
exit: 2
message: /dev/zero.*(is a device)
