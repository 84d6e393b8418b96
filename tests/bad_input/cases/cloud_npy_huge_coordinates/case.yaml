argv:
- geometry
- directions
- a.npy
- b.ply
exit: 2
message: 'a\.npy: .*out of range'
