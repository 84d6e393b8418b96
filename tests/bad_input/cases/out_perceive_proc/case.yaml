argv:
- perceive
- clouds
- -o
- /proc/secplan/x.yaml
exit: 2
message: /proc/secplan
