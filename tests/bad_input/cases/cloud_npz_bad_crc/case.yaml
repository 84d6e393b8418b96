argv:
- perceive
- scene.npz
exit: 2
message: 'scene\.npz: .*Bad CRC-32'
