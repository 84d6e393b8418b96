argv:
- report
- r.jsonl
exit: 2
message: 'r\.jsonl:1: not UTF-8'
