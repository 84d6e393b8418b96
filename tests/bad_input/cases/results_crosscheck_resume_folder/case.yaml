argv:
- crosscheck
- '{examples}/board_onto_plate.yaml'
- --resume
- r.jsonl
- --scheduler
- none
exit: 2
message: '--resume: .*r\.jsonl: is a folder'
