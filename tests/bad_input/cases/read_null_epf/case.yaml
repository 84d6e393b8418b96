argv:
- epf
- /dev/null
exit: 2
message: /dev/null.*(unsupported file type)
