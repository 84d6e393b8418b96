argv:
- crosscheck
- '{examples}/board_onto_plate.yaml'
- --jobs
- '0'
exit: 2
message: '--jobs: expected a positive number'
