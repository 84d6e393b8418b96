argv:
- epf
- nothing.png
exit: 2
message: nothing\.png
