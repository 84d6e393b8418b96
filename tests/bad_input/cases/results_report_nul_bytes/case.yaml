argv:
- report
- r.jsonl
exit: 2
message: 'r\.jsonl:2: a binary file'
