argv:
- perceive
- scene.npz
exit: 2
message: larger than the limit .*set SECPLAN_MAX_CLOUD_POINTS to raise it
env:
  SECPLAN_MAX_CLOUD_POINTS: '20'
