argv:
- perceive
- scene.npz
exit: 2
message: 'scene\.npz: missing array\(s\) labels'
