argv:
- geometry
- synth
- out
- --views
- '0'
exit: 2
message: --views
