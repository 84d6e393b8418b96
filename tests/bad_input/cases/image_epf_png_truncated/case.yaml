argv:
- epf
- a.png
exit: 2
message: 'a\.png: .*cannot decode this file as an image'
