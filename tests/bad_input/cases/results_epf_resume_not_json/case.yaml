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
message: '--resume: .*r\.jsonl:1: not a JSON line'
