argv:
- suite
- generate
- --n
- '2'
- --objects
- 9-3
- -o
- out
exit: 2
message: '--objects: 9 is above 3'
