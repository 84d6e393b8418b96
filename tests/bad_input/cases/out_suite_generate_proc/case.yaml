argv:
- suite
- generate
- --n
- '2'
- -o
- /proc/secplan/x
exit: 2
message: /proc/secplan
