# yaml-language-server: $schema=../ontology/scene.schema.json
# Thesis Sec. 3.3.3, scenario 3: pour the bottle into the bowl. The sauce is inside the
# bottle (absent, A, until poured); an apple lies in the bowl and must be taken out first.
name: pour-into-bowl
objects: [table, bowl, red_apple, bottle, sauce]
supports: [table]
sem:
  - [0, T, N, T, A]
  - [T, 1, T, N, A]
  - [N, T, 2, N, A]
  - [T, N, N, 3, A]
  - [A, A, A, A, 4]
contains: {bottle: sauce}
goal: pour(bottle, bowl)
