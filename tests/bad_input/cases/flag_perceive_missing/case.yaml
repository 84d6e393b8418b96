argv:
- perceive
- nowhere
exit: 2
message: 'nowhere: no such file or folder'
