argv:
- --limit
- yaml=1M
- --limit
- yaml=100
- plan
- scene.yaml
- -q
exit: 2
message: larger than the limit of 100 bytes
