argv:
- epf
- a.png
exit: 2
message: 'a\.png: .*pixels is larger than the limit'
