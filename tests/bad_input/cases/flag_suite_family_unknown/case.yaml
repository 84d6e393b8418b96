argv:
- suite
- generate
- --n
- '2'
- --family
- towr
- -o
- out
exit: 2
message: '--family: unknown family ''towr''.*did you mean'
