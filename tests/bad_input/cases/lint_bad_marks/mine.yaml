actions:
  - id: push
    structure_post: [yes]
