argv:
- --limit
- line=100
- report
- r.jsonl
exit: 2
message: larger than the limit .*set SECPLAN_MAX_LINE_BYTES to raise it, or pass --limit line=SIZE
