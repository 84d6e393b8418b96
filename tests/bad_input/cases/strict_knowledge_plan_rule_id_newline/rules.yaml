rules:
  - {id: "r\n", actions: [cut], kind: knife}
