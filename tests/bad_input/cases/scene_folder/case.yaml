argv:
- plan
- folder
exit: 2
message: folder.*is a folder
