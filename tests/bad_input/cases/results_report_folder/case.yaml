argv:
- report
- r.jsonl
exit: 2
message: 'r\.jsonl: is a folder'
