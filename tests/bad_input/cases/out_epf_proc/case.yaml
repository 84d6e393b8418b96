argv:
- epf
- img.csv
- -o
- /proc/secplan/x.csv
exit: 2
message: /proc/secplan
