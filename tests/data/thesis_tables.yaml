# Facts the ontology tests check against, from the thesis's chapter 3 tables:
# Table 3.1 (atomic actions), Table 3.3 (structure preconditions of main and secondary)
# and Table 3.4 (structure postconditions of main). Marks: yes / no / na, per structure
# 1, 2, 3 (Fig. 3.9). Kept in the repository so the tests never depend on files outside it.
structure_preconditions:  # [number, name, main, secondary]
  - [1, Punch/hit, [yes, yes, yes], [na, na, na]]
  - [2, Flick, [yes, yes, yes], [na, na, na]]
  - [3, Poke, [yes, yes, yes], [na, na, na]]
  - [4, Chop, [yes, yes, no], [na, na, na]]
  - [5, Turn/bore, [yes, yes, yes], [na, na, na]]
  - [6, Cut, [yes, no, no], [yes, yes, no]]
  - [7, Scratch, [yes, yes, yes], [na, na, na]]
  - [8, Scissor-cut/pinch, [yes, no, no], [na, na, na]]
  - [9, 'Squash, squeeze', [yes, no, no], [na, na, na]]
  - [10, Draw, [yes, no, no], [na, na, na]]
  - [11, Push, [yes, yes, no], [na, na, na]]
  - [12, Stir, [no, yes, no], [na, na, na]]
  - [13, Knead, [yes, yes, no], [na, na, na]]
  - [14, Rub/massage, [yes, no, no], [na, na, na]]
  - [15, Lever (rotate wrist y), [yes, yes, yes], [na, na, na]]
  - [16, Scoop, [yes, yes, no], [na, na, na]]
  - [17, Take Down, [yes, yes, no], [na, na, na]]
  - [18, Push down, [yes, yes, no], [na, na, na]]
  - [19, Rip off, [yes, no, no], [na, na, na]]
  - [20, Break off, [yes, no, no], [na, na, na]]
  - [21, Uncover by pick & place, [yes, no, no], [na, na, na]]
  - [22, Uncover by pushing, [yes, no, no], [na, na, na]]
  - [23, Put on top, [yes, yes, no], [yes, yes, no]]
  - [24, Push on top, [yes, yes, no], [yes, yes, no]]
  - [25, Put over, [yes, yes, no], [yes, no, no]]
  - [26, Push over, [yes, yes, no], [yes, no, no]]
  - [27, Push apart, [no, yes, no], [yes, yes, yes]]
  - [28, Push together, [yes, no, no], [yes, yes, yes]]
  - [29, Push from x to y, [yes, no, no], [na, na, na]]
  - [30, Grasp, [yes, yes, no], [na, na, na]]
structure_postconditions:  # [number, name, main]
  - [1, Punch/hit, [yes, yes, yes]]
  - [2, Flick, [yes, yes, yes]]
  - [3, Poke, [yes, yes, yes]]
  - [4, Chop, [yes, yes, no]]
  - [5, Turn/bore, [yes, yes, yes]]
  - [6, Cut, [no, yes, no]]
  - [7, Scratch, [yes, yes, yes]]
  - [8, Scissor-cut/pinch, [yes, no, no]]
  - [9, 'Squash, squeeze', [yes, no, no]]
  - [10, Draw, [yes, no, no]]
  - [11, Push, [yes, yes, no]]
  - [12, Stir, [no, yes, no]]
  - [13, Knead, [yes, yes, no]]
  - [14, Rub/massage, [yes, no, no]]
  - [15, Lever (rotate wrist y), [yes, yes, yes]]
  - [16, Scoop, [yes, yes, no]]
  - [17, Take Down, [yes, yes, no]]
  - [18, Push down, [yes, yes, no]]
  - [19, Rip off, [yes, no, no]]
  - [20, Break off, [yes, no, no]]
  - [21, Uncover by pick & place, [yes, no, no]]
  - [22, Uncover by pushing, [yes, no, no]]
  - [23, Put on top, [yes, yes, no]]
  - [24, Push on top, [yes, yes, no]]
  - [25, Put over, [yes, yes, no]]
  - [26, Push over, [yes, yes, no]]
  - [27, Push apart, [yes, no, no]]
  - [28, Push together, [no, yes, no]]
  - [29, Push from x to y, [yes, no, no]]
  - [30, Grasp, [yes, yes, no]]
atomic_actions:  # Table 3.1
  - {example: with your hand an object, goal: r, name: Punch/hit, nr: 1, type: 1}
  - {example: 'with your finger nail, quickly', goal: r, name: Flick, nr: 2, type: 1}
  - {example: 'with your finger tip, slowly', goal: r, name: Poke, nr: 3, type: 1}
  - {example: 'quickly, with the edge of your hand', goal: d, name: Chop, nr: 4, type: 1}
  - {example: a hole with your finger or your hand, goal: r, name: Turn = bore (rotate wrist x), nr: 5, type: 1}
  - {example: 'slowly, with the edge of your hand', goal: d, name: Cut, nr: 6, type: 1}
  - {example: with your finger nail, goal: d/r, name: Scratch, nr: 7, type: 1}
  - {example: between your fingers, goal: d, name: Scissor-cut/pinch, nr: 8, type: 1}
  - {example: inside your fist, goal: d/r, name: 'Squash, squeeze', nr: 9, type: 1}
  - {example: with finger in sand, goal: d, name: Draw, nr: 10, type: 1}
  - {example: 'regular push, hook-pull, adduct with finger', goal: r, name: Push/pull-without-grasp, nr: 11, type: 1}
  - {example: with finger, goal: r, name: Stir, nr: 12, type: 1}
  - {example: 'kneading dough, etc.', goal: r, name: Knead, nr: 13, type: 1}
  - {example: with your hand someone else's body, goal: r, name: Rub/massage, nr: 14, type: 1}
  - {example: e.g. break open a hole, goal: r, name: Lever (rotate wrist y), nr: 15, type: 1}
  - {example: fill your hand with liquid, goal: d, name: Scoop/ladle, nr: 16, type: 1}
  - {example: one block from a laterally connected group or a pile by pick & place, goal: t, name: Take Down or Pick apart, nr: 17, type: 2}
  - {example: one block from a laterally connected group or a pile by pushing, goal: t, name: Push down or push apart, nr: 18, type: 2}
  - {example: rip a piece off an object, goal: b, name: Rip off, nr: 19, type: 2}
  - {example: break a piece off an object, goal: b, name: Break off, nr: 20, type: 2}
  - {example: pick off an object to uncover another object, goal: b, name: Uncover by pick & place, nr: 21, type: 2}
  - {example: push off an object to uncover another object, goal: b, name: Uncover by pushing, nr: 22, type: 2}
  - {example: two blocks on top of each other or side by side by pick & place, goal: c, name: Put on top or Put together, nr: 23, type: 3}
  - {example: two blocks on top of each other or side by side by pushing, goal: c, name: Push on top or push together, nr: 24, type: 3}
  - {example: put one object above another one to cover it completely, goal: h, name: Put over, nr: 25, type: 3}
  - {example: push one object above another one to cover it completely, goal: h, name: Push over, nr: 26, type: 3}
# Sec. 3.2.1, the object roles by how their relation to main changes during the action
# (typed from the thesis's definitions): primary "initially touches the main object. Changes
# its relation to not-touching"; secondary "initially does not touch the main object. Changes
# its relation to touching"; load "touches/untouches the main and untouches/touches the
# container".
object_roles:
  primary: {start: T, end: N}
  secondary: {start: N, end: T}
  load: {start: [T, N], end: [N, T]}
# Table 3.2, "Summary of ontology of actions": category, sub-category (the objects the hand
# interacts with) and the example actions the thesis lists for it.
action_categories:
  - {category: with_main_support, roles: [main, main_support], examples: [push, punch, flick]}
  - {category: with_main_support, roles: [main, main_support, primary], examples: [push apart, cut, chop]}
  - {category: with_main_support, roles: [main, main_support, secondary], examples: [push together]}
  - {category: with_main_support, roles: [main, main_support, primary, secondary], examples: [push from a to b]}
  - {category: without_main_support, roles: [main, primary, secondary], examples: [pick and place, break off, put on top, pick apart]}
  - {category: with_load_and_container, roles: [main, load, container], examples: [pipetting, pour, drop]}
