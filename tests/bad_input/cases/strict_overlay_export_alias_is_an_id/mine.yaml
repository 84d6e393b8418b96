actions:
  - id: put_on_top
    aliases: [take_down]
