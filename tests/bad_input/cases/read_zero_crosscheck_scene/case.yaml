argv:
- crosscheck
- /dev/zero
- --scheduler
- none
exit: 2
message: /dev/zero.*(is a device)
