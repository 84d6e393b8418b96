argv:
- epf
- frames
- -o
- out
- --scheduler
- none
exit: 2
message: 'frames/a\.png: .*20000x20000 = 400,000,000 pixels'
