actions:
  - id: push
    args: ["main\n"]
