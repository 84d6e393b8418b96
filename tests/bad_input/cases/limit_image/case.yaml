argv:
- epf
- a.png
exit: 2
message: larger than the limit .*set SECPLAN_MAX_IMAGE_PIXELS to raise it
env:
  SECPLAN_MAX_IMAGE_PIXELS: '1000'
