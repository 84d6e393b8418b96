argv:
- --limit
- points=20
- perceive
- scene.npz
exit: 2
message: larger than the limit .*set SECPLAN_MAX_CLOUD_POINTS to raise it, or pass --limit cloud=SIZE
