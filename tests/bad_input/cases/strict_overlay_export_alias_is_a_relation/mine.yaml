actions:
  - id: take_down
    aliases: [beside]
