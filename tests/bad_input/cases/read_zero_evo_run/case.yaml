argv:
- evo
- run
- /dev/zero
- -o
- o.txt
exit: 2
message: /dev/zero.*(is a device, expected a data set folder)
