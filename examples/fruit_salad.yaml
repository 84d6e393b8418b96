# Recipes (ontology/recipes.yaml): prepare_dinner -> make_fruit_salad(apple) -> cut_fruit(apple).
# With --knowledge the lemon must leave the cutting board and the apple go onto it first.
name: fruit-salad
objects: [table, cutting_board, apple, bowl, knife_holder, knife, lemon]
supports: [table]
relations:
  - cutting_board on table
  - apple on table
  - lemon on cutting_board
  - bowl on table
  - knife_holder on table
  - knife on knife_holder
goal: cut(apple, knife); put_on_top(apple_piece1, bowl)
