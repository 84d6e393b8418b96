argv:
- epf
- a.png
exit: 2
message: 'a\.png: .*header says 0x10 pixels'
