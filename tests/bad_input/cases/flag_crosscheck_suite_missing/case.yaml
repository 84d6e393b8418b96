argv:
- crosscheck
- --suite
- nowhere
exit: 2
message: '--suite: nowhere'
