# Issue 18's scene: a cup and an apple side by side on the cutting board, the cucumber on a
# plate. Before pushes kept to their support, `plan --knowledge` for cut(cucumber, knife) put
# the cucumber on the cup and pushed it "together" with the board under the cup.
name: cup-on-board
objects: [table, cup, cutting_board, cucumber, plate, knife_holder, knife, apple]
supports: [table]
relations:
  - cutting_board on table
  - cup on cutting_board
  - apple on cutting_board
  - apple beside cup
  - plate on table
  - cucumber on plate
  - knife_holder on table
  - knife on knife_holder
goal: cut(cucumber, knife)
