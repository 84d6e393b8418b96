actions:
  - id: "on"
    number: 990
    name: On relation
    type: hand_only
    args: [main]
    roles: {main: arg}
    sec: {hand-main: N T N}
    structure_pre: {main: [yes, yes, yes]}
    structure_post: [yes, yes, yes]
    changes_structure: false
