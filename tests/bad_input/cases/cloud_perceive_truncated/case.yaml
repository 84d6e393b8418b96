argv:
- perceive
- clouds
exit: 2
message: 'clouds/a\.ply: truncated'
