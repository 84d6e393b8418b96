"""``secplan run SCENE --goal G``: the action-perception loop in a simulated cell."""

from __future__ import annotations

import argparse
import json
import sys

from secplan.cli.common import add_knowledge_option
from secplan.errors import InputError

EXAMPLES = """\
examples:
  secplan run examples/board_onto_plate.yaml                      # kinematic cell, scene's goal
  secplan run examples/cut_cucumber.yaml --knowledge --inject miss-cut-piece --json
  secplan run examples/board_onto_plate.yaml --inject drop:red_apple --record run1
  secplan run examples/push_apple_to_pedestal.yaml --inject push:red_apple
  secplan run examples/fruit_salad.yaml --knowledge --recipe prepare_dinner --layer symbolic
  secplan run examples/board_onto_plate.yaml --backend sim        # pybullet cell, KUKA iiwa
  secplan run examples/board_onto_plate.yaml --backend sim --inject drop:cutting_board --record run1

backends are found through the entry-point group secplan.robot (see docs/robot.md,
"Backends are plugins"); installed now: {backends}.

exit status: 0 goal reached, 1 stopped (no plan, unreachable target, repeated failure;
the message says why), 2 bad input.
"""

DEFAULT_BACKEND = "kinematic"
#: what secplan's own backends are, for the help text (third-party ones are listed by name)
KNOWN = {"kinematic": "fast, no physics", "sim": "pybullet cell: KUKA iiwa, IK, ruckig, DMPs, "
         "RGB-D cameras -> geometry perception"}


def register(subparsers, common) -> None:
    from secplan.plugins import ROBOT, names

    backends = names(ROBOT)  # entry-point metadata only: nothing is imported
    listed = ", ".join(backends) or "none"
    p = subparsers.add_parser(
        "run", parents=[common],
        help=f"perceive, plan and execute a goal in a simulated cell (backends: {listed})",
        description="The action-perception loop (thesis Fig. 3.11): perceive the scene, plan, "
        "execute action by action, observe the SEM after every movement primitive and compare "
        "the observed SEC with the action's template; on a mismatch replan from the perceived "
        "scene, with no plan stop and say why.",
        epilog=EXAMPLES.format(backends=listed), formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene", metavar="SCENE", help="scene file (YAML)")
    p.add_argument("--goal", "-g", metavar="G", help="target action (default: the scene's goal)")
    p.add_argument("--backend", metavar="NAME", default=DEFAULT_BACKEND,
                   help="a registered backend (group secplan.robot), default kinematic: "
                   + "; ".join(f"{n} ({KNOWN[n]})" if n in KNOWN else n for n in backends))
    add_knowledge_option(p)
    p.add_argument("--recipe", metavar="R", help="run a recipe (ontology/recipes.yaml) instead of --goal")
    p.add_argument("--layer", choices=("merged", "symbolic"), default="merged",
                   help="merged (default): rules inside the SEC search; symbolic: a symbolic "
                   "plan's targets, replanned at the level that failed (docs/symbolic.md)")
    p.add_argument("--symbolic-planner", choices=("fast-downward", "pyperplan", "native"),
                   default="fast-downward", help="with --layer symbolic (default fast-downward)")
    p.add_argument("--inject", metavar="FAULT", default=None,
                   help="miss-cut-piece, drop:OBJECT, push:OBJECT or unreachable:OBJECT")
    from secplan.outputs import add_output

    add_output(p, "--record", kind="dir", metavar="DIR",
               help="write per-step images, observed SECs, plans and a log (a folder that "
               "holds files only with --force)")
    p.add_argument("--max-replans", type=int, default=4, metavar="N",
                   help="stop after N replans (default 4)")
    p.add_argument("--json", action="store_true", help="machine-readable result")
    p.set_defaults(func=run_command)


def make_cell(scene, backend: str):
    """The backend object for ``--backend``: the factory registered under that name in the
    entry-point group ``secplan.robot``, called with the scene (``sim`` needs the robot
    extra: pybullet, ruckig, movement_primitives, open3d)."""
    from secplan.plugins import robot_backend

    return robot_backend(backend)(scene)


def run_command(args: argparse.Namespace) -> int:
    from secplan.robot.faults import parse_fault
    from secplan.robot.loop import Recorder, run_loop
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.scene import load_scene

    from secplan.plugins import ROBOT, check_name

    if args.max_replans < 0:
        raise InputError("--max-replans: must be >= 0")
    check_name(ROBOT, args.backend, what="backend", flag="--backend")  # before any file is read
    onto = load_ontology(getattr(args, "ontology", None) or [])
    kn = None
    if args.knowledge is not None:
        kn = load_knowledge(None if args.knowledge == "default" else args.knowledge, ontology=onto)
    scene = load_scene(args.scene)
    if args.recipe is not None and args.goal is not None:
        raise InputError("--recipe: give either --goal or --recipe, not both")
    if args.recipe is not None:
        from secplan.sec.recipes import load_recipes, recipe_goal

        goal = recipe_goal(load_recipes(ontology=onto), args.recipe, scene)
    else:
        goal = args.goal or scene.goal
    if not goal:
        raise InputError(f"{args.scene}: no --goal given and the scene has no goal: line")
    from secplan.sec.goal import parse_goal, resolve_goal, support_names

    if args.layer == "symbolic" or args.recipe is not None:
        resolve_goal(scene, goal, onto, field="--recipe" if args.recipe else "--goal")
    else:
        parse_goal(goal, onto, scene.names, support_names(scene))
    fault = parse_fault(args.inject, scene.names) if args.inject else None
    cell = make_cell(scene, args.backend)
    from secplan.progress import spinner

    show = not args.json and sys.stderr.isatty()
    with spinner("starting", enabled=show) as say:
        res = run_loop(cell, goal, onto, knowledge=kn, fault=fault, max_replans=args.max_replans,
                       recorder=Recorder(args.record), progress=say if show else None,
                       layer=args.layer, symbolic_planner=args.symbolic_planner)
    if args.json:
        sys.stdout.write(json.dumps(res.to_json(), indent=2) + "\n")
    else:
        for e in res.executed:
            mark = "ok  " if e["ok"] else "FAIL"
            print(f"  {mark} {e['action']}" + (f"  ({e['reason']})" if "reason" in e else ""))
        print(f"{res.status}: {len(res.executed)} action(s) executed, {res.replans} replan(s)"
              + (f" - {res.reason}" if res.reason else ""))
    return 0 if res.status == "done" else 1
