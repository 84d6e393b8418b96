argv:
- epf
- a.png
exit: 2
message: 'a\.png: .*without its IHDR'
