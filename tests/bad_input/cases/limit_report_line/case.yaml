argv:
- report
- r.jsonl
exit: 2
message: larger than the limit .*set SECPLAN_MAX_LINE_BYTES to raise it
env:
  SECPLAN_MAX_LINE_BYTES: '100'
