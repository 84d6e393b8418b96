actions:
  - id: push
    structure_pree: {}
