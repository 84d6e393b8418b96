# yaml-language-server: $schema=../ontology/scene.schema.json
# Thesis Sec. 3.3.3, scenario 2: pick and place the cutting board on top of the plate.
# Two apples lie on the board (a tower, structure 3): both must go first, lower id first.
name: board-onto-plate
objects: [table, red_apple, green_apple, cutting_board, plate]
supports: [table]
sem:
  - [0, N, N, T, T]
  - [N, 1, N, T, N]
  - [N, N, 2, T, N]
  - [T, T, T, 3, N]
  - [T, N, N, N, 4]
goal: put_on_top(cutting_board, plate)
