argv:
- geometry
- synth
- /proc/secplan/x
exit: 2
message: /proc/secplan
