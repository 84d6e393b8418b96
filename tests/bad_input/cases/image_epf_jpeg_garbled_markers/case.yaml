argv:
- epf
- a.jpg
exit: 2
message: 'a\.jpg: .*markers are corrupt'
