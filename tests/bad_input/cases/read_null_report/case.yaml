argv:
- report
- /dev/null
exit: 2
message: /dev/null.*(is a device)
