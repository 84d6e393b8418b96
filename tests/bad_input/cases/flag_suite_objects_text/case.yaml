argv:
- suite
- generate
- --n
- '2'
- --objects
- many
- -o
- out
exit: 2
message: '--objects: expected LOW-HIGH'
