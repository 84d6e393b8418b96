rules:
  - {id: r, actions: [cut], kind: knife}
  - {id: r, actions: [cut], kind: knife}
