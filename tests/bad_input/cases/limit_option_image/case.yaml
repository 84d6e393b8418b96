argv:
- --limit
- pixels=1000
- epf
- a.png
exit: 2
message: larger than the limit .*set SECPLAN_MAX_IMAGE_PIXELS to raise it, or pass --limit image=SIZE
