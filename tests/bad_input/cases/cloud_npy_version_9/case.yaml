argv:
- geometry
- directions
- a.npy
- b.ply
exit: 2
message: 'a\.npy: .*cannot read as \.npy|version'
