recipes:
  a:
    steps: [push(red_apple)]
  a:
    steps: [push(red_apple)]
