argv:
- --limit
- text=100
- epf
- img.csv
exit: 2
message: larger than the limit .*set SECPLAN_MAX_TEXT_BYTES to raise it, or pass --limit text=SIZE
