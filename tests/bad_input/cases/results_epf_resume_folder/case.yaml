argv:
- epf
- frames
- -o
- out
- --resume
- r.jsonl
- --scheduler
- none
exit: 2
message: '--resume: .*r\.jsonl: is a folder'
