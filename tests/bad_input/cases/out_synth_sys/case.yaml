argv:
- geometry
- synth
- /sys/secplan-out/x
exit: 2
message: /sys/secplan-out
