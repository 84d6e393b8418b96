argv:
- epf
- img.csv
- -o
- input.txt/x.csv
exit: 2
message: input\.txt/x.*is a file
