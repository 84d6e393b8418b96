argv:
- suite
- generate
- --n
- '0'
- -o
- out
exit: 2
message: '--n: expected a positive number'
