argv:
- perceive
- scene.npz
exit: 2
message: 'scene\.npz: .*cannot read as \.npz|corrupt'
