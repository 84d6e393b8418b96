argv:
- report
- r.jsonl
exit: 2
message: larger than the limit .*set SECPLAN_MAX_RESULTS_BYTES to raise it
env:
  SECPLAN_MAX_RESULTS_BYTES: '100'
