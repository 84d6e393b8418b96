argv:
- plan
- scene.yaml
- -q
exit: 2
message: 'goal: 1,001 stages, more than 1,000'
