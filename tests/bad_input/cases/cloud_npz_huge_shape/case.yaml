argv:
- perceive
- scene.npz
exit: 2
message: 'scene\.npz: .*points: the header promises 7200000000 bytes'
