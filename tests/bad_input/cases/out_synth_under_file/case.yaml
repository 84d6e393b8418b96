argv:
- geometry
- synth
- input.txt/x
exit: 2
message: input\.txt/x.*is a file
