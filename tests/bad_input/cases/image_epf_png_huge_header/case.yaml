argv:
- epf
- a.png
exit: 2
message: 'a\.png: .*20000x20000 = 400,000,000 pixels'
