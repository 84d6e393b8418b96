argv:
- epf
- a.bmp
exit: 2
message: 'a\.bmp: .*40000x40000'
