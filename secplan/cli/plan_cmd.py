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
from secplan.outputs import add_output
from secplan.sec.planner import RANK_HELP, SEARCH_HELP, SEARCHES
from secplan.sec.search import ALL_PLANS_DEPTH, DEFAULT_LIMITS, RANKS

#: the choices of --layer and --symbolic-planner, written out so that building the parser reads
#: no entry points (docs/architecture.md, "Start-up"): 'merged' is the core's own search, every
#: other layer an entry point of the group secplan.layer (the pddl plugin registers 'symbolic';
#: tests/cli/test_startup_imports.py pins that the names and PLANNERS agree with it)
LAYERS = ("merged", "symbolic")
PLANNERS = ("fast-downward", "pyperplan", "native")

EXAMPLES = """\
examples:
  secplan plan examples/board_onto_plate.yaml --goal "put_on_top(cutting_board, plate)"
  secplan plan examples/board_onto_plate.yaml --goal "put_on_top(main=cutting_board, secondary=plate)"
  secplan plan examples/cut_cucumber.yaml --knowledge          # the scene's own goal: line
  secplan plan examples/pour_into_bowl.yaml --json
  secplan plan examples/board_onto_plate.yaml --all --max-depth 4
  secplan plan examples/board_onto_plate.yaml --render plan.svg
  secplan plan examples/board_onto_plate.yaml --goal "on(cutting_board, plate), on(red_apple, table)"
  secplan plan examples/cut_cucumber.yaml --goal "cut(cucumber, knife); put_on_top(cucumber_piece1, plate)"
  secplan plan examples/kitchen_tray.yaml --search anytime --timeout 10   # 20 objects
  secplan plan examples/cut_cucumber.yaml --knowledge --layer symbolic --json
  secplan plan examples/fruit_salad.yaml --knowledge --recipe prepare_dinner
  secplan plan examples/fruit_salad.yaml --knowledge --recipe "make_fruit_salad(apple)" \
      --layer symbolic --symbolic-planner pyperplan

layers (docs/symbolic.md): 'merged' (default) folds the knowledge rules into the SEC search;
'symbolic' first plans over kinds and relations with a unified-planning engine, whose
steps become the SEC planner's targets (thesis Fig. 3.22).

goals: a target action ACTION(OBJ, ...) - the plan ends with it; relations the final scene
must hold - on(x, y), beside(x, y), touching(x, y), inside(x, y), absent(x), each may be
negated with 'not ' - separated by commas; or stages separated by ';', taken in order.

exit status: 0 solved, 1 no plan within the limits (the message says which), 2 bad input.
"""


def register(sub, common) -> None:
    p = sub.add_parser("plan", parents=[common], help="plan the actions that reach a goal",
                       description="Plan over afforded structure-changing actions (thesis Sec. "
                       "3.2.6) with A* (default), which returns the plan breadth-first search "
                       "would. A target-action goal is reached when the target's preconditions "
                       "hold and the plan ends with the target; a relational goal when the "
                       "relations hold. Plans are the shortest, then those changing the fewest "
                       "touching relations, ties broken by object id then action number.",
                       epilog=EXAMPLES, formatter_class=formatter())
    p.add_argument("scene", metavar="SCENE", help="scene file (YAML)")
    p.add_argument("--goal", "-g", metavar="G",
                   help="target action 'put_on_top(cutting_board, plate)', relations "
                   "'on(cutting_board, plate), not touching(cup, box)', or stages separated by "
                   "';' (default: the scene's goal: line)")
    add_knowledge_option(p)
    p.add_argument("--recipe", metavar="R",
                   help="plan a recipe instead of --goal: NAME or NAME(ARG, ...) from --recipes")
    p.add_argument("--recipes", metavar="FILE",
                   help="recipe file (default: the shipped ontology/recipes.yaml)")
    p.add_argument("--layer", choices=LAYERS, default="merged",
                   help="merged: knowledge rules as extra preconditions of the SEC search "
                   "(default, measured faster: docs/symbolic.md); symbolic: a symbolic plan "
                   "first, its steps the SEC planner's targets")
    p.add_argument("--symbolic-planner", choices=PLANNERS, default="fast-downward",
                   help="with --layer symbolic: the unified-planning engine (fast-downward, "
                   "default; pyperplan) or secplan's own breadth-first search (native)")
    p.add_argument("--max-depth", type=int, default=DEFAULT_LIMITS.max_depth, metavar="N",
                   help="most actions in a plan, the target included (default: no depth "
                   f"limit; --all enumerates to {ALL_PLANS_DEPTH})")
    p.add_argument("--max-nodes", type=int, default=DEFAULT_LIMITS.max_nodes, metavar="N",
                   help="most states to expand (default: no node limit)")
    p.add_argument("--timeout", type=float, default=DEFAULT_LIMITS.timeout, metavar="S",
                   help=f"seconds before giving up; anytime search improves its plan until then "
                   f"(default {DEFAULT_LIMITS.timeout:g})")
    p.add_argument("--max-memory", type=int, default=DEFAULT_LIMITS.max_mib, metavar="MIB",
                   dest="max_mib", help="stop when the process holds more than MIB MiB "
                   f"(default {DEFAULT_LIMITS.max_mib})")
    p.add_argument("--rank", choices=("auto", *RANKS), default="auto",
                   help="what the best plan is: " + "; ".join(f"{k}: {v}" for k, v in
                                                               RANK_HELP.items()))
    p.add_argument("--search", choices=SEARCHES, default="astar",
                   help="; ".join(f"{k}: {v}" for k, v in SEARCH_HELP.items()))
    p.add_argument("--weight", type=float, default=2.0, metavar="W",
                   help="with --search wastar: the heuristic's weight, >= 1 (default 2)")
    p.add_argument("--all", action="store_true", dest="all_solutions",
                   help="list all plans up to --max-depth, ranked")
    p.add_argument("--max-solutions", type=int, default=50, metavar="N",
                   help="with --all: stop after N plans (default 50)")
    p.add_argument("--json", action="store_true", help="machine-readable result")
    add_output(p, "--render", metavar="FILE", help="draw the plan as a storyboard (.svg or .png)")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress display")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import math

    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene

    for name in ("max_depth", "max_nodes", "max_solutions", "max_mib"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            raise InputError(f"--{name.replace('_', '-')}: must be at least 1")
    if not math.isfinite(args.timeout) or args.timeout <= 0:
        raise InputError(f"--timeout: must be a positive number of seconds, got {args.timeout}")
    if not math.isfinite(args.weight) or args.weight < 1:
        raise InputError(f"--weight: must be a number >= 1, got {args.weight}")
    if args.all_solutions and args.search not in ("astar", "bfs"):
        raise InputError(f"--all: lists every plan by length; it cannot be combined with "
                         f"--search {args.search}")
    if args.render and not args.render.lower().endswith((".svg", ".png")):
        raise InputError(f"--render: {args.render!r} must end in .svg or .png")
    if args.render:
        from secplan.atomic import check_writable

        check_writable(args.render)  # fail now, not after a long search
    onto = ontology_from(args)
    kn = knowledge_from(args, onto)
    scene = load_scene(args.scene)
    if args.goal is not None and not args.goal.strip():
        raise InputError("--goal: empty goal; write e.g. 'put_on_top(cutting_board, plate)'")
    if args.recipe is not None and args.goal is not None:
        raise InputError("--recipe: give either --goal or --recipe, not both")
    if args.recipes is not None and args.recipe is None:
        raise InputError("--recipes: names a recipe file for --recipe; give --recipe too")
    if args.recipe is not None:
        from secplan.sec.recipes import load_recipes, recipe_goal

        goal = recipe_goal(load_recipes(args.recipes, ontology=onto), args.recipe, scene)
    else:
        goal = args.goal or scene.goal
    if not goal:
        raise InputError(f"{args.scene}: no --goal given and the scene has no goal: line")
    import sys

    from secplan.progress import spinner

    show = not (args.quiet or args.json) and sys.stderr.isatty()
    on_plan = None
    if args.search == "anytime" and not args.json:
        def on_plan(found) -> None:
            print(f"  found a plan of {len(found.plan)} action(s) after "
                  f"{found.seconds:.2f} s", flush=True)
    symbolic = None
    with spinner("searching", enabled=show) as say:
        def progress(expanded: int, generated: int) -> None:
            say(f"searching: {expanded} expanded, {generated} generated")

        options = dict(max_depth=args.max_depth, max_nodes=args.max_nodes, timeout=args.timeout,
                       max_mib=args.max_mib, rank=args.rank, search=args.search, weight=args.weight, all_solutions=args.all_solutions,
                       max_solutions=args.max_solutions, progress=progress if show else None,
                       on_plan=on_plan)
        if args.layer != "merged":
            from secplan.plugins import planning_layer
            from secplan.sec.goal import resolve_goal

            plan_layer = planning_layer(args.layer)  # the pddl plugin's, for 'symbolic'
            field = "--goal" if args.goal is not None else ("--recipe" if args.recipe else "goal")
            parsed = resolve_goal(scene, goal, onto, field=field)
            symbolic = plan_layer(scene, parsed, onto, knowledge=kn,
                                  planner=args.symbolic_planner, **options)
            result = symbolic.sec
        else:
            result = plan(scene, goal, onto, knowledge=kn, **options)

    if symbolic is not None and result is None:  # no symbolic plan
        sp = symbolic.symbolic
        if args.json:
            emit_json({"status": "unsolvable" if sp.status == "unsolvable" else "limit",
                       "goal": goal, "layer": "symbolic", "symbolic": symbolic.to_json(),
                       "plan": []})
        else:
            why = ("no symbolic plan reaches it" if sp.status == "unsolvable"
                   else f"the symbolic planner stopped ({sp.reason})")
            print(f"no plan for {goal}: {why}" + (f" - {sp.reason}" if sp.reason and
                                                  sp.status == "unsolvable" else "")
                  + f" ({sp.planner}, {sp.seconds * 1000:.1f} ms)")
        return 1

    rendered = None
    if args.render and result.solved:
        from secplan.sec.render import render_plan

        render_plan(scene, result, args.render)
        rendered = f"wrote {args.render}"
    elif args.render:
        rendered = f"no plan to draw: {args.render} not written"
    if args.json:
        data = result.to_json()
        data["layer"] = args.layer
        data["symbolic"] = symbolic.to_json() if symbolic is not None else None
        emit_json(data)
    else:
        if symbolic is not None:
            sp = symbolic.symbolic
            print(f"symbolic plan ({sp.planner}, {sp.seconds * 1000:.1f} ms): "
                  + " ; ".join(sp.labels()))
        _print(result, scene)
    if rendered:
        print(rendered, file=sys.stderr if args.json else sys.stdout)
    return 0 if result.solved else 1


def _print(result, scene) -> None:
    st = f"{result.expanded} expanded, {result.generated} generated, {result.seconds * 1000:.1f} ms"
    if not result.solved:
        if result.status == "limit":
            bound = (f"; a plan needs at least {result.bound} action(s)"
                     if result.bound is not None else "")
            print(f"no plan for {result.goal}: search stopped at the {result.limit} limit"
                  f"{bound} ({st})")
        else:
            print(f"no plan for {result.goal}: unsolvable - no sequence of afforded actions "
                  f"reaches its preconditions ({st})")
        return
    quality = f"; optimal under --rank {result.rank}" if result.rank == "length" else ""
    if not result.optimal:
        quality = (f"; not proven optimal, the best has at least {result.bound} action(s)"
                   if result.bound is not None else "; not proven optimal")
    print(f"plan for {result.goal}: {len(result.plan)} action(s), "
          f"{result.changed_relations()} changed relation(s){quality}")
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
