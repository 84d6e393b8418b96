argv:
- run
- '{examples}/board_onto_plate.yaml'
- --backend
- real
exit: 2
message: '--backend: unknown backend ''real''; registered: '
