argv:
- geometry
- directions
- a.npy
- b.ply
exit: 2
message: 'a\.npy: expected an \(N, 3\) array'
