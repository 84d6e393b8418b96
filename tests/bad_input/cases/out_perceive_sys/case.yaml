argv:
- perceive
- clouds
- -o
- /sys/secplan-out/x.yaml
exit: 2
message: /sys/secplan-out
