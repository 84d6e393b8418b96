actions:
  - id: push
    structure_pree: {}
  - id: pull
    typ: x
