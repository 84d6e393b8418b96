argv:
- epf
- /dev/zero
exit: 2
message: /dev/zero.*(unsupported file type)
