argv:
- epf
- frames
- -o
- out
- --scheduler
- none
exit: 2
message: 'frames/a\.png: .*cannot decode this file as an image'
