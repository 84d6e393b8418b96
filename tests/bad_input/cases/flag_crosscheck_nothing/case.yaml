argv:
- crosscheck
exit: 2
message: give SCENE files or --suite
