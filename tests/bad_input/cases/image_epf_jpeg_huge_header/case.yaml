argv:
- epf
- a.jpg
exit: 2
message: 'a\.jpg: .*30000x30000 = 900,000,000 pixels'
