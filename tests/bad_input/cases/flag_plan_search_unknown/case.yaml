argv:
- plan
- '{examples}/board_onto_plate.yaml'
- --search
- dfs
exit: 2
message: '--search: invalid choice: ''dfs'''
