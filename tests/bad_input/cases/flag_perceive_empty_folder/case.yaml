argv:
- perceive
- empty
exit: 2
message: 'empty: no point clouds'
