# secplan action ontology (built-in).
#
# Sources: thesis Tables 3.1 (number, name, type, goal), 3.2 (category), 3.3 (structure
# preconditions), 3.4 (structure postconditions) and Figs. 3.5-3.6 (SEC templates).
# Decisions where the thesis is silent are written down in docs/ontology.md.
#
# Field reference (the JSON Schema is ontology/actions.schema.json):
#   args        the roles a goal names, in positional order (main first)
#   roles       how every role is bound: arg (named by the goal), rests_on (what ROLE rests
#               on), touching (everything touching ROLE except objects bound to other roles),
#               ground (the support at the bottom of ROLE's tower), contents (objects hidden
#               inside ROLE), new (a new piece made from ROLE). The hand is implicit.
#   sec         the SEC template: one row of relations per role pair, over the keyframes.
#               T touching, N not touching, A the first role of the pair is absent
#               (hidden inside / under the second), * any relation (not in the last keyframe).
#               The first keyframe is the layer-1 precondition, the last one the effect.
#   structure_pre   Table 3.3: allowed structures 1, 2, 3 (Fig. 3.9) per role.
#   structure_post  Table 3.4: possible structures of main after the action.
#   changes_structure  the effect changes the SEM (Sec. 3.2.6 flag).
#   intermediate       the planner may insert the action as an intermediate step. Only
#                      rearrangements are: actions that hide, load or destroy objects are
#                      goals only (docs/ontology.md, "intermediate steps").
#   same_support  pairs of roles [A, B] whose objects must rest on a common object at the
#               start: a push moves an object along its support (docs/semantics.md, "Pushes").
#   role_aliases  deprecated role names of this action -> their current names (accepted in
#               overlays and goals with a DeprecationWarning; docs/semantics.md, "Roles").
#   needs_knowledge    the SEC level cannot decide it without object knowledge (thesis
#                      Sec. 3.3.2: stirring and levering; docs/semantics.md, "Knead").
#   primitives  layer 3: movement primitives for the robot plugin.
version: 1
actions:
  # ---------------------------------------------------------------- type 1: hand-only
  - id: punch
    number: 1
    name: Punch/hit
    aliases: [punch/hit, hit]
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: with your hand an object
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, yes]}
    structure_post: [yes, yes, yes]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, strike)", "home()"]

  - id: flick
    number: 2
    name: Flick
    aliases: []
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: with your finger nail, quickly
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, yes]}
    structure_post: [yes, yes, yes]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, flick)", "home()"]

  - id: poke
    number: 3
    name: Poke
    aliases: []
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: with your finger tip, slowly
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, yes]}
    structure_post: [yes, yes, yes]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, press)", "home()"]

  - id: chop
    number: 4
    name: Chop
    aliases: []
    type: hand_only
    goal: destroy
    category: with_main_support
    example: quickly, with the edge of your hand
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, chop)", "home()"]

  - id: bore
    number: 5
    name: Turn/bore
    aliases: ["turn/bore", "turn = bore (rotate wrist x)", turn]
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: a hole with your finger or your hand
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, yes]}
    structure_post: [yes, yes, yes]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "rotate(main, wrist_x)", "home()"]

  - id: cut
    number: 6
    name: Cut
    aliases: []
    type: hand_only
    goal: destroy
    category: with_main_support
    example: slowly, with the edge of your hand (a robot uses a knife as tool)
    args: [main, tool]
    roles:
      main: arg
      tool: arg
      main_support: {rests_on: main}
      tool_support: {rests_on: tool}
      piece: {new: main}
    sec:
      hand-tool:          N T T T N
      tool-tool_support:  T N N N T
      tool-main:          N N T N N
      main-main_support:  T T T T T
      piece-main:         A A A T T
      piece-main_support: A A A T T
    structure_pre: {main: [yes, no, no], tool: [yes, yes, no]}
    structure_post: [no, yes, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(tool, approach)", "grasp(tool)", "move(tool, lift)", "move(main, cut_start)", "move(main, cut_through)", "move(tool_support, place)", "release(tool)", "home()"]

  - id: scratch
    number: 7
    name: Scratch
    aliases: []
    type: hand_only
    goal: destroy/rearrange
    category: with_main_support
    example: with your finger nail
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, yes]}
    structure_post: [yes, yes, yes]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, scratch)", "home()"]

  - id: scissor_cut
    number: 8
    name: Scissor-cut/pinch
    aliases: [scissor-cut, pinch]
    type: hand_only
    goal: destroy
    category: with_main_support
    example: between your fingers
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "pinch(main)", "home()"]

  - id: squash
    number: 9
    name: Squash, squeeze
    aliases: [squeeze]
    type: hand_only
    goal: destroy/rearrange
    category: with_main_support
    example: inside your fist
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "squeeze(main)", "release(main)", "home()"]

  - id: draw
    number: 10
    name: Draw
    aliases: []
    type: hand_only
    goal: destroy
    category: with_main_support
    example: with finger in sand
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, draw_path)", "home()"]

  - id: push
    number: 11
    name: Push
    aliases: [push/pull-without-grasp, pull]
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: regular push, hook-pull, adduct with finger
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, push_path)", "home()"]

  - id: stir
    number: 12
    name: Stir
    aliases: []
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: with finger
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [no, yes, no]}
    structure_post: [no, yes, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: true
    primitives: ["move(main, approach)", "move(main, stir_circle)", "home()"]

  - id: knead
    number: 13
    name: Knead
    aliases: []
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: kneading dough, etc.
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, knead)", "home()"]

  - id: rub
    number: 14
    name: Rub/massage
    aliases: [massage]
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: with your hand someone else's body
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, rub)", "home()"]

  - id: lever
    number: 15
    name: Lever (rotate wrist y)
    aliases: [lever]
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: e.g. break open a hole
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, yes]}
    structure_post: [yes, yes, yes]
    changes_structure: false
    intermediate: false
    needs_knowledge: true
    primitives: ["move(main, approach)", "rotate(main, wrist_y)", "home()"]

  - id: scoop
    number: 16
    name: Scoop
    aliases: [scoop/ladle, ladle]
    type: hand_only
    goal: destroy
    category: with_main_support
    example: fill your hand with liquid
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main: N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, scoop)", "home()"]

  # ---------------------------------------------------------------- type 2: separation
  - id: take_down
    number: 17
    name: Take Down
    aliases: [take down or pick apart, pick apart]
    type: separation
    goal: take_down
    category: without_main_support
    example: one block from a laterally connected group or a pile by pick & place
    args: [main]
    roles: {main: arg, primary: {touching: main}, ground: {ground: main}}
    sec:
      hand-main:    N T T T N
      main-primary: T T N N N
      main-ground:  "* * N T T"
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(main, lift)", "move(ground, place)", "release(main)", "home()"]

  - id: push_down
    number: 18
    name: Push down
    aliases: [push down or push apart]
    type: separation
    goal: take_down
    category: with_main_support
    example: one block from a laterally connected group or a pile by pushing
    args: [main]
    roles: {main: arg, primary: {touching: main}, ground: {ground: main}}
    sec:
      hand-main:    N T N
      main-primary: T T N
      main-ground:  "* * T"
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, push_off)", "home()"]

  - id: rip_off
    number: 19
    name: Rip off
    aliases: []
    type: separation
    goal: break
    category: without_main_support
    example: rip a piece off an object
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}, ground: {ground: main}, piece: {new: main}}
    sec:
      hand-main:         N T T N
      main-main_support: T T T T
      piece-main:        A A N N
      piece-ground:      A A N T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(main, rip)", "move(ground, place)", "release(piece)", "home()"]

  - id: break_off
    number: 20
    name: Break off
    aliases: []
    type: separation
    goal: break
    category: without_main_support
    example: break a piece off an object
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}, ground: {ground: main}, piece: {new: main}}
    sec:
      hand-main:         N T T N
      main-main_support: T T T T
      piece-main:        A A N N
      piece-ground:      A A N T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(main, bend)", "move(ground, place)", "release(piece)", "home()"]

  - id: uncover_pick_place
    number: 21
    name: Uncover by pick & place
    aliases: [uncover by pick & place, uncover]
    type: separation
    goal: break
    category: without_main_support
    example: pick off an object to uncover another object
    args: [main]
    roles: {main: arg, primary: {touching: main}, hidden: {contents: main}, ground: {ground: main}}
    sec:
      hand-main:    N T T T N
      main-primary: T T N N N
      main-ground:  "* * N T T"
      hidden-main:  A A N N N
      hidden-ground: A A T T T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: true
    intermediate: true
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(main, lift)", "move(ground, place)", "release(main)", "home()"]

  - id: uncover_push
    number: 22
    name: Uncover by pushing
    aliases: [uncover by pushing]
    type: separation
    goal: break
    category: with_main_support
    example: push off an object to uncover another object
    args: [main]
    roles: {main: arg, primary: {touching: main}, hidden: {contents: main}, ground: {ground: main}}
    sec:
      hand-main:     N T N
      main-primary:  T T N
      main-ground:   "* * T"
      hidden-main:   A A N
      hidden-ground: A A T
    same_support: [[main, primary]]
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: true
    intermediate: true
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main, push_off)", "home()"]

  # ---------------------------------------------------------------- type 3: release determined
  - id: put_on_top
    number: 23
    name: Put on top
    aliases: [put on top or put together, pick and place, pick_and_place, put_together]
    type: release_determined
    goal: construct
    category: without_main_support
    example: two blocks on top of each other or side by side by pick & place
    args: [main, secondary]
    roles: {main: arg, secondary: arg_or_support, primary: {touching: main}}
    sec:
      hand-main:      N T T T N
      main-primary:   T T N N N
      main-secondary: N N N T T
    structure_pre: {main: [yes, yes, no], secondary: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: true
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(main, lift)", "move(secondary, place_on)", "release(main)", "home()"]

  - id: push_on_top
    number: 24
    name: Push on top
    aliases: [push on top or push together]
    type: release_determined
    goal: construct
    category: with_main_support
    example: two blocks on top of each other or side by side by pushing
    args: [main, secondary]
    roles: {main: arg, secondary: arg_or_support, primary: {touching: main}}
    sec:
      hand-main:      N T T N
      main-primary:   T T N N
      main-secondary: N N T T
    same_support: [[main, secondary]]
    structure_pre: {main: [yes, yes, no], secondary: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: true
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(secondary, push_onto)", "home()"]

  - id: put_over
    number: 25
    name: Put over
    aliases: [put over]
    type: release_determined
    goal: hide
    category: without_main_support
    example: put one object above another one to cover it completely
    args: [main, secondary]
    roles: {main: arg, secondary: arg, primary: {touching: main}, secondary_support: {rests_on: secondary}}
    sec:
      hand-main:              N T T T N
      main-primary:           T T N N N
      main-secondary_support: "* * N T T"
      secondary-main:         N N N A A
    structure_pre: {main: [yes, yes, no], secondary: [yes, no, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(main, lift)", "move(secondary, cover)", "release(main)", "home()"]

  - id: push_over
    number: 26
    name: Push over
    aliases: [push over]
    type: release_determined
    goal: hide
    category: with_main_support
    example: push one object above another one to cover it completely
    args: [main, secondary]
    roles: {main: arg, secondary: arg, primary: {touching: main}, secondary_support: {rests_on: secondary}}
    sec:
      hand-main:              N T T N
      main-primary:           T T N N
      main-secondary_support: "* * T T"
      secondary-main:         N N A A
    same_support: [[main, secondary]]
    structure_pre: {main: [yes, yes, no], secondary: [yes, no, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(secondary, push_over)", "home()"]

  # ------------------------------------------------ actions 27-30 (Tables 3.3/3.4 only)
  - id: push_apart
    number: 27
    name: Push apart
    aliases: [push apart]
    type: separation
    goal: rearrange
    category: with_main_support
    example: push two touching objects apart along their support
    args: [main, primary]
    roles: {main: arg, primary: arg, main_support: {rests_on: main}}
    role_aliases: {secondary: primary}
    sec:
      hand-main:            N T N
      main-primary:         T T N
      main-main_support:    T T T
      primary-main_support: T T T
    same_support: [[main, primary]]
    structure_pre: {main: [no, yes, no], primary: [yes, yes, yes]}
    structure_post: [yes, no, no]
    changes_structure: true
    intermediate: true
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(primary, push_away)", "home()"]

  - id: push_together
    number: 28
    name: Push together
    aliases: [push together, push to]
    type: release_determined
    goal: construct
    category: with_main_support
    example: push one object along its support until it touches another
    args: [main, secondary]
    roles: {main: arg, secondary: arg, main_support: {rests_on: main}}
    sec:
      hand-main:              N T N
      main-secondary:         N T T
      main-main_support:      T T T
      secondary-main_support: T T T
    same_support: [[main, secondary]]
    structure_pre: {main: [yes, no, no], secondary: [yes, yes, yes]}
    structure_post: [no, yes, no]
    changes_structure: true
    intermediate: true
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(secondary, push_to)", "home()"]

  - id: push_from_to
    number: 29
    name: Push from x to y
    aliases: [push from x to y, push from a to b]
    type: hand_only
    goal: rearrange
    category: with_main_support
    example: push an object from one free place on its support to another
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main:         N T N
      main-main_support: T T T
    structure_pre: {main: [yes, no, no]}
    structure_post: [yes, no, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "move(main_support, push_path)", "home()"]

  - id: grasp
    number: 30
    name: Grasp
    aliases: []
    type: hand_only
    goal: rearrange
    category: without_main_support
    example: close the hand around an object and let go again
    args: [main]
    roles: {main: arg, main_support: {rests_on: main}}
    sec:
      hand-main:         N T N
      main-main_support: T T T
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: false
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "release(main)", "home()"]

  # ---------------------------------------------- load and container (Table 3.2)
  - id: pour
    number: 31
    name: Pour
    aliases: [unload, drop]
    type: release_determined
    goal: unload
    category: with_load_and_container
    example: pour the content of a bottle into a bowl
    args: [main, container]
    roles: {main: arg, container: arg, main_support: {rests_on: main}, load: {contents: main}}
    sec:
      hand-main:         N T T T N
      main-main_support: T N N T T
      main-container:    N N N N N
      load-main:         A A N N N
      load-container:    A A T T T
    structure_pre: {main: [yes, yes, no], container: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: true
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(main, lift)", "move(container, pour_above)", "rotate(main, pour)", "move(main_support, place)", "release(main)", "home()"]

  - id: fill
    number: 32
    name: Fill (loading)
    aliases: [load, pipette, pipetting]
    type: release_determined
    goal: load
    category: with_load_and_container
    example: take up a load (liquid, sand) from a container into the main object
    args: [main, load]
    roles: {main: arg, load: arg, main_support: {rests_on: main}, container: {rests_on: load}}
    sec:
      hand-main:         N T T T N
      main-main_support: T N N T T
      load-container:    T T T N N
      load-main:         N N T A A
    structure_pre: {main: [yes, yes, no], load: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
    intermediate: false
    needs_knowledge: false
    primitives: ["move(main, approach)", "grasp(main)", "move(load, dip)", "move(main, lift)", "move(main_support, place)", "release(main)", "home()"]
