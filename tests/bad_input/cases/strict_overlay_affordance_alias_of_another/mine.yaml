actions:
  - id: take_down
    aliases: [pick_and_place]
