argv:
- epf
- img.csv
- -o
- /sys/secplan-out/x.csv
exit: 2
message: /sys/secplan-out
