argv:
- perceive
- clouds
- -o
- clouds
exit: 2
message: clouds.*is a folder
