argv:
- evo
- run
- /dev/null
- -o
- o.txt
exit: 2
message: /dev/null.*(is a device, expected a data set folder)
