argv:
- crosscheck
- /dev/null
- --scheduler
- none
exit: 2
message: /dev/null.*(is a device)
