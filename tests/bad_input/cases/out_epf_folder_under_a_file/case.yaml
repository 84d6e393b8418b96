argv:
- epf
- frames
- -o
- input.txt/out
exit: 2
message: input\.txt/out.*is a file
