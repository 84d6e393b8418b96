"""An ontology overlay that several tests share: a new intermediate action, ``slide_under``,
written as the list entry an overlay file holds under ``actions:`` (importable as
``overlay_data`` because tests/ is on the test path, like ``sec_strategies``)."""

SLIDE_UNDER = """\
  - id: slide_under
    number: 40
    name: Slide under
    type: release_determined
    args: [main, secondary]
    roles: {main: arg, secondary: arg, primary: {touching: main}}
    sec:
      hand-main: N T N
      main-primary: T N N
      main-secondary: N T T
    structure_pre: {main: [yes, yes, no], secondary: [yes, yes, no]}
    structure_post: [yes, yes, no]
    changes_structure: true
"""
