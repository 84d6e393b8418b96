argv:
- --limit
- bytes=1M
- plan
- scene.yaml
- -q
exit: 2
message: 'argument --limit: expected KIND=SIZE with KIND one of yaml'
