argv:
- epf
- a.jpg
exit: 2
message: 'a\.jpg: .*without a frame header'
