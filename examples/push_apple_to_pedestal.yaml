# yaml-language-server: $schema=../ontology/scene.schema.json
# Thesis Sec. 3.3.3, scenario 1: push the red apple to the pedestal, which the green
# apple touches. The preconditions already hold: the plan is the target action alone.
name: push-apple-to-pedestal
objects: [table, green_apple, pedestal, red_apple]
supports: [table]
sem:
  - [0, T, T, T]
  - [T, 1, T, N]
  - [T, T, 2, N]
  - [T, N, N, 3]
goal: push_together(red_apple, pedestal)
