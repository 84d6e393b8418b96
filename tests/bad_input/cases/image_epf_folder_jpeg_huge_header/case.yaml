argv:
- epf
- frames
- -o
- out
- --scheduler
- none
exit: 2
message: 'frames/a\.jpg: .*30000x30000 = 900,000,000 pixels'
