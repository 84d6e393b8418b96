argv:
- perceive
- clouds
- -o
- input.txt/x.yaml
exit: 2
message: input\.txt/x.*is a file
