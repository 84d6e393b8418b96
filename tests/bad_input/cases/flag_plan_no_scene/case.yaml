argv:
- plan
exit: 2
message: 'required: SCENE'
