argv:
- perceive
- scene.npz
exit: 2
message: 'scene\.npz: .*points: expected numbers'
