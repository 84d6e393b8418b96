argv:
- validate
- /dev/zero
- plan.txt
exit: 2
message: /dev/zero.*(is a device)
