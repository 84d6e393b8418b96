argv:
- --limit
- points=20
- geometry
- directions
- a.ply
- b.ply
exit: 2
message: 'a\.ply: 30 points is larger than the limit of 20 points'
