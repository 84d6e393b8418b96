argv:
- geometry
- directions
- a.npy
- b.ply
exit: 2
message: 'a\.npy: .*promises 23999999976 bytes'
