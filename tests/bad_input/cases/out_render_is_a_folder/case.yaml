argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --render
- folder.svg
- -q
exit: 2
message: folder\.svg.*is a folder
