argv:
- --limit
- points=50
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: larger than the limit .*set SECPLAN_MAX_CLOUD_POINTS to raise it, or pass --limit cloud=SIZE
