# yaml-language-server: $schema=../ontology/scene.schema.json
# Thesis Sec. 3.3.3, scenario 4: cut the cucumber with the knife (the knife stands in its
# holder). On the SEC level this is immediate; with --knowledge ("cutting happens on a
# cutting board") the apple must leave the board and the cucumber go onto it first.
name: cut-cucumber
objects: [table, cucumber, green_apple, cutting_board, knife_holder, knife]
supports: [table]
sem:
  - [0, T, N, T, T, N]
  - [T, 1, N, N, N, N]
  - [N, N, 2, T, N, N]
  - [T, N, T, 3, N, N]
  - [T, N, N, N, 4, T]
  - [N, N, N, N, T, 5]
goal: cut(cucumber, knife)
