rules:
  - {id: "my rule", actions: [cut], kind: knife}
