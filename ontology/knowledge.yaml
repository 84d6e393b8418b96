# Default knowledge rules (thesis Sec. 3.3.3 and Fig. 3.22): object knowledge the SEC level
# lacks. Enabled with `--knowledge`; a rule adds a precondition to the listed actions.
#
#   role             which role of the action the rule is about (default main)
#   rests_on_kind    the role's object must rest on an object of one of these kinds
#   kind             the role's object must be of one of these kinds
#   contains_kind    the role's object must hold (on top or inside) an object of these kinds
version: 1
rules:
  - id: cut_on_board
    actions: [cut, chop]
    role: main
    rests_on_kind: [cutting_board]
    reason: cutting and chopping happen on a cutting board
  - id: stir_liquid
    actions: [stir]
    role: main
    contains_kind: [liquid, sauce, water, soup, milk]
    reason: only a container holding a liquid can be stirred
  # optional object knowledge: without --knowledge knead is decided on the SEC level, which
  # the thesis says suffices for kneading (Sec. 3.3.2; docs/semantics.md, "Knead and friends")
  - id: knead_dough
    actions: [knead]
    role: main
    kind: [dough]
    reason: only dough is kneaded
  - id: lever_tool
    actions: [lever]
    role: main
    kind: [lid, lever, crowbar]
    reason: levering needs an object made to be levered
  - id: cut_with_blade
    actions: [cut]
    role: tool
    kind: [knife]
    reason: a cut needs a blade
