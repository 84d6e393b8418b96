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
message: '--resume: .*r\.jsonl:2: a binary file'
