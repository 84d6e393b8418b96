argv:
- suite
- generate
- --n
- '2'
- -o
- input.txt/x
exit: 2
message: input\.txt/x.*is a file
