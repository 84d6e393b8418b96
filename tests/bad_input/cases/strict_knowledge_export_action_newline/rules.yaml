rules:
  - {id: r, actions: ["cut\n"], kind: knife}
