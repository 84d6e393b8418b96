# Recipes (thesis Sec. 3.2.5): named lists of target actions and other recipes, expanded in
# order into the goal sequence the symbolic layer plans (docs/symbolic.md).
#
#   params   names a recipe takes; a step writes them where an object goes
#   steps    ACTION(ARG, ...) with an ontology action id, or RECIPE(ARG, ...) / RECIPE
#
# An argument is a parameter, a parameter's piece (PARAM_piece1: the first piece a cut of the
# object makes), or an object term resolved against the scene: a scene object's name, or a
# kind exactly one scene object has (an object's kind is its name unless the scene's kinds:
# says otherwise).
version: 1
recipes:
  cut_fruit:
    params: [fruit]
    steps:
      - cut(fruit, knife)
  make_fruit_salad:
    params: [fruit]
    steps:
      - cut_fruit(fruit)
      - put_on_top(fruit_piece1, bowl)
  prepare_dinner:            # three levels: prepare_dinner -> make_fruit_salad -> cut_fruit
    steps:
      - make_fruit_salad(apple)
  cut_cucumber:
    steps:
      - cut(cucumber, knife)
  serve_cucumber:
    steps:
      - cut_cucumber
      - put_on_top(cucumber_piece1, plate)
