argv:
- plan
- /dev/null
- -q
exit: 2
message: /dev/null.*(is a device|unknown)
