argv:
- suite
- generate
- --n
- '2'
- --max-objects
- '99'
- -o
- out
exit: 2
message: '--max-objects: expected 3..16'
