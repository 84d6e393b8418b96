actions:
  - id: push
    structure_pree: {main: [yes, yes, yes]}
