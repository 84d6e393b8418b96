argv:
- validate
- /dev/null
- plan.txt
exit: 2
message: /dev/null.*(is a device)
