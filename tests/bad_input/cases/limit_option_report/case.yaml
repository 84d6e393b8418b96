argv:
- --limit
- results=100
- report
- r.jsonl
exit: 2
message: larger than the limit .*set SECPLAN_MAX_RESULTS_BYTES to raise it, or pass --limit results=SIZE
