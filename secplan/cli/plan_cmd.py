"""``secplan plan SCENE --goal G``: the native SEC planner."""

from __future__ import annotations

import argparse

from secplan.cli.common import (
    add_knowledge_option,
    emit_json,
    formatter,
    knowledge_from,
    ontology_from,
)
from secplan.errors import InputError

EXAMPLES = """\
examples:
  secplan plan examples/board_onto_plate.yaml --goal "put_on_top(cutting_board, plate)"
  secplan plan examples/board_onto_plate.yaml --goal "put_on_top(main=cutting_board, secondary=plate)"
  secplan plan examples/cut_cucumber.yaml --knowledge          # the scene's own goal: line
  secplan plan examples/pour_into_bowl.yaml --json
  secplan plan examples/board_onto_plate.yaml --all --max-depth 4
  secplan plan examples/board_onto_plate.yaml --render plan.svg

exit status: 0 solved, 1 no plan within the limits (the message says which), 2 bad input.
"""


def register(sub, common) -> None:
    p = sub.add_parser("plan", parents=[common], help="plan the actions that reach a goal action",
                       description="Breadth-first planning over afforded structure-changing "
                       "actions (thesis Sec. 3.2.6). The goal is reached when the target action's "
                       "preconditions hold; the plan ends with the target action. Plans are the "
                       "shortest, then those changing the fewest touching relations, ties broken "
                       "by object id then action number.",
                       epilog=EXAMPLES, formatter_class=formatter())
    p.add_argument("scene", metavar="SCENE", help="scene file (YAML)")
    p.add_argument("--goal", "-g", metavar="G",
                   help="target action, e.g. 'put_on_top(cutting_board, plate)' (default: the "
                   "scene's goal: line)")
    add_knowledge_option(p)
    p.add_argument("--max-depth", type=int, default=10, metavar="N",
                   help="most actions in a plan, the target included (default 10)")
    p.add_argument("--max-nodes", type=int, default=2_000_000, metavar="N",
                   help="most states to expand (default 2000000)")
    p.add_argument("--timeout", type=float, default=60.0, metavar="S",
                   help="seconds before giving up (default 60)")
    p.add_argument("--search", choices=("astar", "bfs", "greedy"), default="astar",
                   help="astar (default; returns the plans breadth-first search would), bfs, "
                   "or greedy (a first plan quickly, not necessarily the best)")
    p.add_argument("--all", action="store_true", dest="all_solutions",
                   help="list all plans up to --max-depth, ranked")
    p.add_argument("--max-solutions", type=int, default=50, metavar="N",
                   help="with --all: stop after N plans (default 50)")
    p.add_argument("--json", action="store_true", help="machine-readable result")
    p.add_argument("--render", metavar="FILE", help="draw the plan as a storyboard (.svg or .png)")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress display")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene

    for name in ("max_depth", "max_nodes", "max_solutions"):
        if getattr(args, name) < 1:
            raise InputError(f"--{name.replace('_', '-')}: must be at least 1")
    if args.timeout <= 0:
        raise InputError("--timeout: must be positive")
    if args.render and not args.render.lower().endswith((".svg", ".png")):
        raise InputError(f"--render: {args.render!r} must end in .svg or .png")
    onto = ontology_from(args)
    kn = knowledge_from(args, onto)
    scene = load_scene(args.scene)
    goal = args.goal or scene.goal
    if not goal:
        raise InputError(f"{args.scene}: no --goal given and the scene has no goal: line")
    progress, stop = _progress(args)
    try:
        result = plan(scene, goal, onto, knowledge=kn, max_depth=args.max_depth,
                      max_nodes=args.max_nodes, timeout=args.timeout, search=args.search,
                      all_solutions=args.all_solutions, max_solutions=args.max_solutions,
                      progress=progress)
    finally:
        stop()
    if args.render and result.solved:
        from secplan.sec.render import render_plan

        render_plan(scene, result, args.render)
    if args.json:
        emit_json(result.to_json())
    else:
        _print(result, scene)
    return 0 if result.solved else 1


def _progress(args):
    if args.quiet or args.json:
        return None, lambda: None
    import sys

    if not sys.stderr.isatty():
        return None, lambda: None
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    bar = Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                   transient=True)
    bar.start()
    tid = bar.add_task("searching", total=None)

    def update(expanded: int, generated: int) -> None:
        bar.update(tid, description=f"searching: {expanded} expanded, {generated} generated")

    return update, bar.stop


def _print(result, scene) -> None:
    st = f"{result.expanded} expanded, {result.generated} generated, {result.seconds * 1000:.1f} ms"
    if not result.solved:
        if result.status == "limit":
            print(f"no plan for {result.goal}: search stopped at the {result.limit} limit ({st})")
        else:
            print(f"no plan for {result.goal}: unsolvable - no sequence of afforded actions "
                  f"reaches its preconditions ({st})")
        return
    print(f"plan for {result.goal}: {len(result.plan)} action(s), "
          f"{result.changed_relations()} changed relation(s)")
    for i, step in enumerate(result.plan, 1):
        ch = ", ".join(f"{c['objects']} {c['from']}->{c['to']}" for c in step.changed)
        print(f"  {i}. {step.label():<40} {ch}")
    for k, alt in enumerate(result.alternatives, 2):
        print(f"  alternative {k}: " + " ; ".join(s.label() for s in alt))
    if result.limit == "max-solutions":
        print(f"  (the {len(result.alternatives) + 1} best plans; more exist: raise --max-solutions)")
    elif result.limit:
        print(f"  (listing stopped at the {result.limit} limit: longer plans were not enumerated)")
    print(f"  ({st})")
