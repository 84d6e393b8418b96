argv:
- plan
- /dev/zero
- -q
exit: 2
message: /dev/zero.*(is a device|unknown)
