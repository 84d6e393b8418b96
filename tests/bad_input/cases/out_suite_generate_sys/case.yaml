argv:
- suite
- generate
- --n
- '2'
- -o
- /sys/secplan-out/x
exit: 2
message: /sys/secplan-out
