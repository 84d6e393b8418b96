"""``secplan scene show``, ``secplan scene check`` and ``secplan affordance``."""

from __future__ import annotations

import argparse

from secplan.cli.common import (
    add_knowledge_option,
    emit_json,
    formatter,
    knowledge_from,
    ontology_from,
)

SCENE_EXAMPLES = """\
examples:
  secplan scene show examples/board_onto_plate.yaml
  secplan scene show examples/board_onto_plate.yaml --object cutting_board
  secplan scene show examples/pour_into_bowl.yaml --json
  secplan scene check examples/kitchen_tray.yaml
"""

AFF_EXAMPLES = """\
examples:
  secplan affordance examples/board_onto_plate.yaml --main red_apple
  secplan affordance examples/cut_cucumber.yaml --main cucumber --secondary knife --json
  secplan affordance examples/cut_cucumber.yaml --main cucumber --knowledge
  secplan affordance examples/push_apple_to_pedestal.yaml --main green_apple --primary pedestal --secondary red_apple
"""


def register(sub, common) -> None:
    p = sub.add_parser("scene", help="inspect a scene file",
                       description="Inspect a scene: objects, SEM, derived on/beside relations "
                       "and the Fig. 3.9 structures around an object.",
                       epilog=SCENE_EXAMPLES, formatter_class=formatter())
    ssub = p.add_subparsers(dest="scene_command", metavar="SUBCOMMAND")
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])
    show = ssub.add_parser("show", help="print a scene",
                           epilog=SCENE_EXAMPLES, formatter_class=formatter())
    show.add_argument("scene", metavar="SCENE", help="scene file (YAML)")
    show.add_argument("--object", metavar="X", help="also decompose the scene around X")
    show.add_argument("--json", action="store_true", help="machine-readable scene")
    show.set_defaults(func=_show)
    check = ssub.add_parser("check", help="check a scene file (exit 0: it loads; 2: the problem)",
                            description="Load a scene with every check the other commands make "
                            "(the same loader, so the same message): duplicate keys, names, "
                            "containers, relations, finite positions and positive sizes.",
                            epilog=SCENE_EXAMPLES, formatter_class=formatter())
    check.add_argument("scene", metavar="SCENE", help="scene file (YAML)")
    check.set_defaults(func=_check)

    a = sub.add_parser("affordance", parents=[common], help="what can be done with an object",
                       description="Scene affordance (thesis Sec. 3.2.5): for every action, "
                       "allowed, denied (with the failing layer and reason) or needs_knowledge; "
                       "layer 3 lists the movement primitives of allowed actions. Objects "
                       "are chosen in the thesis's columns (Table 3.8): main, primary (what "
                       "main separates from), secondary (what main joins). A role not given is "
                       "tried with every object and the working ones are listed.",
                       epilog=AFF_EXAMPLES, formatter_class=formatter())
    a.add_argument("scene", metavar="SCENE", help="scene file (YAML)")
    a.add_argument("--main", required=True, metavar="M", help="the object the hand moves")
    a.add_argument("--primary", metavar="P",
                   help="the object main separates from (push_apart's argument; for "
                   "put_on_top and other lifts it must be one main touches)")
    a.add_argument("--secondary", metavar="S",
                   help="the object main joins (put_on_top, push_together, ...); for an "
                   "action whose other argument is a tool, container or load (cut, pour, "
                   "fill) that argument, as in Table 3.3's right-hand column")
    add_knowledge_option(a)
    a.add_argument("--json", action="store_true",
                   help="machine-readable verdicts: per action allowed/denied/needs_knowledge, "
                   "the failing layer, reasons, bindings and layer-3 primitives")
    a.set_defaults(func=_affordance)


def _check(args: argparse.Namespace) -> int:
    from secplan.sec.scene import load_scene

    scene = load_scene(args.scene)
    supports = sum(1 for i in range(len(scene.names)) if scene.world.is_support(i))
    print(f"{args.scene}: ok ({len(scene.names)} objects, {supports} support(s))")
    return 0


def _show(args: argparse.Namespace) -> int:
    from secplan.sec.scene import load_scene
    from secplan.sec.sem import sem_matrix, subgraphs

    scene = load_scene(args.scene)
    G = scene.graph()
    rel = scene.relations()
    parts = subgraphs(G, args.object) if args.object else None
    if args.json:
        out = {"name": scene.name, "objects": scene.names,
               "supports": [n for n in G.nodes if G.nodes[n]["support"]],
               "sem": sem_matrix(G), **rel, "goal": scene.goal}
        if parts is not None:
            out["subgraphs"] = parts
        emit_json(out)
        return 0
    names = scene.names
    print(f"scene {scene.name} ({scene.source}): {len(names)} objects")
    width = max(len(n) for n in names)
    m = sem_matrix(G)
    print(" " * (width + 2) + " ".join(f"{i:>2}" for i in range(len(names))))
    for i, row in enumerate(m):
        print(f"{names[i]:>{width}}  " + " ".join(f"{c!s:>2}" for c in row))
    for a, b in rel["on"]:
        print(f"  {a} on {b}")
    for a, b in rel["beside"]:
        print(f"  {a} beside {b}")
    if rel["absent"]:
        print(f"  absent: {', '.join(rel['absent'])}")
    if scene.goal:
        print(f"  goal: {scene.goal}")
    if parts is not None:
        print(f"structures around {args.object}:")
        for s in parts:
            other = f", {s['other']}" if s["other"] else ""
            print(f"  structure {s['structure']}: {s['main']} on {', '.join(s['support'])}{other}")
    return 0


def _affordance(args: argparse.Namespace) -> int:
    from secplan.sec.affordance import affordance
    from secplan.sec.scene import load_scene

    onto = ontology_from(args)
    kn = knowledge_from(args, onto)
    scene = load_scene(args.scene)
    verdicts = affordance(scene, onto, args.main, primary=args.primary,
                          secondary=args.secondary, knowledge=kn)
    if args.json:
        emit_json({"scene": scene.name, "main": args.main, "primary": args.primary,
                   "secondary": args.secondary, "knowledge": kn is not None,
                   "actions": [v.to_json() for v in verdicts]})
        return 0
    mark = {"allowed": "X", "denied": "-", "needs_knowledge": "n"}
    for v in verdicts:
        line = f"{mark[v.verdict]} {v.action.number:>2} {v.action.id:<20}"
        if v.verdict == "allowed":
            sec = ""
            if len(v.action.args) > 1:
                role = v.action.args[1]
                objs = sorted({b[role] for b in v.bindings})
                sec = f" {role}: {', '.join(objs)}"
            print(f"{line} allowed{sec}")
            print(f"{'':>26}layer 3: {'; '.join(v.primitives)}")
        else:
            print(f"{line} {v.verdict} [{v.layer}] {'; '.join(v.reasons)}")
    n = sum(v.verdict == "allowed" for v in verdicts)
    print(f"\n{n} of {len(verdicts)} actions allowed for main {args.main}")
    return 0
