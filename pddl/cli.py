"""CLI of the PDDL plugin: ``pddl export``, ``validate``, ``crosscheck``, ``suite generate``.

``register`` imports nothing heavy; the handlers import the planners and unified-planning
integrations when they run.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from secplan import readers
from secplan.errors import InputError
from secplan.outputs import add_output

EXPORT_EXAMPLES = """\
examples:
  secplan pddl export examples/board_onto_plate.yaml -o out/     # goal from the scene file
  secplan pddl export examples/cut_cucumber.yaml --knowledge -o out/
  secplan pddl export examples/board_onto_plate.yaml --goal "on(cutting_board, plate)" -o out/
  secplan pddl export examples/cut_cucumber.yaml -o out/ \\
      --goal "cut(cucumber, knife); put_on_top(cucumber_piece1, cutting_board)"
  secplan pddl export --domain-only -o out/
  secplan pddl export --suite suite300 -o ipc/      # domain.pddl + p01.pddl ... (the IPC layout)
  secplan pddl export examples/board_onto_plate.yaml --encoding grounded -o out/   # no axioms
  secplan pddl export examples/board_onto_plate.yaml -o out/ --force   # replace an earlier export

Then, with Fast Downward:
  python DRIVER out/domain.pddl out/problem.pddl --search "astar(blind())"

Fast Downward is not on PATH: the 'pddl' extra (pip install 'secplan[pddl]') installs it
inside the up-fast-downward package, and DRIVER is its fast-downward.py:
  {driver}
(SymK's, for symk-opt, is up_symk/symk/fast-downward.py). Its plan file (sas_plan) is what
'secplan validate SCENE sas_plan' checks.
"""
VALIDATE_EXAMPLES = """\
examples:
  secplan validate examples/board_onto_plate.yaml examples/board_onto_plate.plan
  secplan validate examples/cut_cucumber.yaml examples/cut_cucumber_knowledge.plan --knowledge
  secplan validate examples/cut_cucumber.yaml sas_plan --knowledge     # Fast Downward's plan
  secplan validate scene.yaml plan.txt --goal "put_on_top(a, b)" --json

plan file format (IPC, as Fast Downward writes it and 'pddl export' 's problem takes; the
shipped examples/*.plan are such files):
  ; a comment: ';' to the end of the line, blank lines ignored
  (put_on_top red_apple table)            intermediate steps: (ACTION OBJECT ...), objects
  (put_on_top green_apple table)          in the action's argument order (main first)
  (goal-put_on_top cutting_board plate)   the target, last and only last: (goal-ACTION ...)
  A cut's target names the new piece too: (goal-cut cucumber knife cucumber_piece1). For a
  goal in stages, (pass-stage STAGE NEXT) marks where a relation stage holds (optional here).
  Objects are PDDL names, lower case (the problem file lists them: ; name PDDL SCENE).

exit codes: 0 valid, 1 invalid (the failing step and precondition are printed), 2 bad input
"""
CROSSCHECK_EXAMPLES = """\
examples:
  secplan crosscheck examples/*.yaml
  secplan crosscheck examples/cut_cucumber.yaml --knowledge --planners fast-downward-opt,symk-opt
  secplan suite generate --n 300 --seed 1 -o suite/ && secplan crosscheck --suite suite/ --jobs 2
  secplan crosscheck --suite suite/ --results run.jsonl         # one JSON line per problem
  secplan crosscheck --suite suite/ --resume run.jsonl          # after Ctrl-C or a crash
  secplan crosscheck --suite big/ --planners none --scheduler tcp://head:8786
  secplan report run.jsonl --html run.html
  secplan crosscheck examples/board_onto_plate.yaml --up-check --planners fast-downward-opt,up:secplan
  secplan crosscheck examples/board_onto_plate.yaml --top-k 5
exit codes: 0 all agree (undecided problems are listed), 1 a disagreement or a planner error,
  2 bad input
"""
REPORT_EXAMPLES = """\
examples:
  secplan crosscheck --suite suite/ --results run.jsonl && secplan report run.jsonl
  secplan report run.jsonl --html run.html --csv run-tables/   # page + one CSV per table
  secplan report run.jsonl --time-limit 60 --problems suite/     # limit and problem files
  secplan report run.jsonl --cactus cactus.svg                   # the cactus plot alone
"""
SUITE_EXAMPLES = """\
examples:
  secplan suite generate --n 300 --seed 1 -o suite/                  # the old families, 3-16 objects
  secplan suite generate --n 40 --family tray_towers,nested --objects 20-38 -o scale/
  secplan suite generate --n 1000 --family board_towers,nested,mixed --objects 10-40 -o big/
  secplan suite generate --n 10 --family tower --objects 8 -o towers8/
  secplan suite generate --n 20 --family blocks_kitchen --objects 25 -o bw20/   # 20 blocks + 4
  secplan suite generate --n 100 --family kitchen_goals --objects 20-40 -o goals/
families: tower, clutter, container, board, unsolvable (3-16 objects);
  scale: tray_towers, board_towers, nested, mixed (10-40 objects, plans of about 5-15 actions);
  blocksworld: blocks (11-101 objects: the table and 10-100 blocks, uniformly random states,
  complete goals), blocks_kitchen (12-120: with cups, plates, a cutting board);
  relational goals: kitchen_goals (10-40: 2-5 literals, solvable by construction)
"""


def register(subparsers, common) -> None:
    """Add the plugin's sub-commands."""
    p = subparsers.add_parser("pddl", help="export PDDL domain and problem files",
                              description="Translate the ontology and a scene to PDDL.")
    sub = p.add_subparsers(dest="pddl_command", metavar="COMMAND")
    e = sub.add_parser("export", parents=[common], help="write domain.pddl and problem.pddl",
                       description="Write domain.pddl (and problem.pddl) that Fast Downward reads.",
                       epilog=EXPORT_EXAMPLES.format(driver=_driver_text()),
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    e.add_argument("scene", nargs="?", metavar="SCENE", help="scene YAML file")
    e.add_argument("--goal", "-g", help="target action, e.g. 'put_on_top(cutting_board, plate)', "
                   "relations, e.g. 'on(a, b), not touching(c, d)', or stages separated by ';' "
                   "(default: the scene's goal)")
    _knowledge_arg(e)
    e.add_argument("--domain-only", action="store_true", help="write domain.pddl only (every target)")
    e.add_argument("--suite", metavar="DIR", help="a folder written by 'secplan suite generate': "
                   "one domain.pddl for the whole suite and p01.pddl, p02.pddl, ... (the IPC "
                   "layout; index.txt names each problem's scene)")
    e.add_argument("--encoding", choices=("derived", "grounded"), default="derived",
                   help="derived (one domain with derived predicates; default) or grounded (per "
                   "problem, no axioms: with --suite each problem gets pNN-domain.pddl)")
    add_output(e, "-o", "--out", kind="dir", files=_export_files, required=True, metavar="DIR",
               help="output folder: domain.pddl and problem.pddl")
    e.set_defaults(func=_export)
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])

    v = subparsers.add_parser("validate", parents=[common], help="check an IPC plan in the native simulator",
                              description="Run a plan file (IPC format) through the SEC simulator.",
                              epilog=VALIDATE_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    v.add_argument("scene", metavar="SCENE", help="scene file (YAML) the plan starts in")
    v.add_argument("plan", metavar="PLAN", help="plan file: one '(action arg ...)' per line")
    v.add_argument("--goal", "-g", help="the plan's goal, any form 'pddl export' takes "
                   "(default: the scene's goal)")
    _knowledge_arg(v)
    v.add_argument("--json", action="store_true", help="print the result as JSON")
    v.set_defaults(func=_validate)

    c = subparsers.add_parser("crosscheck", parents=[common], help="native planner vs PDDL planners",
                              description="Plan each problem natively and with PDDL planners; "
                              "validate every plan both ways and compare optimal lengths.",
                              epilog=CROSSCHECK_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("scenes", nargs="*", metavar="SCENE",
                   help="scene files, each planned for its goal: (or --goal)")
    c.add_argument("--goal", "-g", help="goal for every SCENE (default: each scene's goal)")
    c.add_argument("--suite", metavar="DIR", help="a folder written by 'secplan suite generate'")
    c.add_argument("--planners", default="fast-downward-opt",
                   help="comma-separated: fast-downward-opt, fast-downward, symk-opt, pyperplan "
                   "(derived-predicate files), and up:fast-downward-opt, up:fast-downward, "
                   "up:symk-opt, up:symk, up:pyperplan, up:secplan (UP engines on the UP model); "
                   "or 'none': the native planner only, each plan replayed in the native simulator")
    c.add_argument("--up-check", action="store_true",
                   help="also validate every native plan with UP's SequentialPlanValidator on the "
                   "UP model (where the locality check passes)")
    c.add_argument("--encoding", choices=("grounded", "derived"), default="grounded",
                   help="PDDL encoding the planners get: grounded (per problem, no axioms; "
                   "Fast Downward runs astar(lmcut()); problems it cannot express fall back to "
                   "derived) or derived (derived predicates; blind A*); default %(default)s")
    c.add_argument("--top-k", type=int, metavar="K",
                   help="instead: compare the K best native plans (lengths, costs) with SymK's top-K")
    _knowledge_arg(c)
    from secplan.scaleout import add_options

    add_options(c)
    c.add_argument("--timeout", type=float, default=120.0, help="seconds per planner and problem")
    add_output(c, "--repro", kind="dir", metavar="DIR", default="crosscheck-repro",
                   help="where reproductions of disagreements go (default: %(default)s)")
    c.add_argument("--json", action="store_true", help="print the results as JSON")
    c.set_defaults(func=_crosscheck)

    r = subparsers.add_parser("report", help="summarise a crosscheck results file",
                              description="A crosscheck --results file (of a run anywhere: a "
                              "cluster, an interrupted run) in the field's forms: the "
                              "disagreements first, the crosscheck summary, coverage per solver "
                              "and family, IPC quality and agile scores, time-outs, expansions; "
                              "an HTML page with a cactus plot; CSV files of every table. "
                              "Definitions: docs/pddl.md, 'Reports'.",
                              epilog=REPORT_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("results", metavar="RESULTS.jsonl",
                   help="a results file written by 'crosscheck --results' (or --resume)")
    add_output(r, "--html", metavar="FILE", help="also write one self-contained HTML page "
                   "(opens offline): the tables and the cactus plot")
    add_output(r, "--cactus", metavar="SVG", help="also write the cactus plot alone as an SVG "
               "file (for a README or a paper)")
    add_output(r, "--csv", kind="dir", metavar="DIR", files=_csv_files,
               help="also write every table as a CSV file in DIR (" + ", ".join(_CSV_FILES) + ")")
    r.add_argument("--time-limit", type=_positive_seconds, default=None, metavar="S",
                   help="the run's time limit in seconds, where time-outs are drawn and the "
                   "agile score ends (default: the one the results record, else 120)")
    r.add_argument("--problems", metavar="DIR", default=None,
                   help="folder of the problem files (NAME.yaml), for links where the "
                   "results name no file")
    r.add_argument("--json", action="store_true", help="print the problems' records as JSON")
    r.set_defaults(func=_report)

    s = subparsers.add_parser("suite", help="generate problem suites",
                              description="Random but meaningful scenes and goals.")
    ssub = s.add_subparsers(dest="suite_command", metavar="COMMAND")
    g = ssub.add_parser("generate", help="write N random problems",
                        description="Write N scenes with goals (towers, clutter, containers, "
                        "cutting boards, unsolvable cases; 3-16 objects; or the scale families, "
                        "10-40 objects; random Blocksworld, 10-100 blocks; relational goals on "
                        "kitchen scenes) and suite.yaml. See docs/generators.md.",
                        epilog=SUITE_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    g.add_argument("--n", type=int, required=True, help="number of problems")
    g.add_argument("--seed", type=int, default=0, help="random seed (default 0): the same seed "
                   "writes the same suite")
    g.add_argument("--max-objects", type=int, default=None,
                   help="largest scenes (3-16; default 16); the smallest are 3")
    g.add_argument("--family", metavar="NAME[,NAME...]",
                   help="families to cycle through (default: tower, clutter, container, board, "
                   "unsolvable)")
    g.add_argument("--objects", metavar="LOW-HIGH",
                   help="object counts, e.g. 10-40 or 12 (default: 3-16, or 3-MAX with "
                   "--max-objects); clipped to each family's limits")
    add_output(g, "-o", "--out", kind="dir", required=True, metavar="DIR",
               help="folder to write the scenes and suite.yaml to (created if missing; a "
               "folder that holds files only with --force)")
    from secplan.scaleout import add_options

    add_options(g, default="none", results=False)
    g.set_defaults(func=_suite_generate)
    s.set_defaults(func=lambda a: (s.print_help(), 2)[1])


def _export_files(args, out: str) -> list[str]:
    """The files ``pddl export -o DIR`` writes."""
    if getattr(args, "suite", None):
        return [str(Path(out) / "domain.pddl")]
    names = ["domain.pddl"] if args.domain_only else ["domain.pddl", "problem.pddl"]
    return [str(Path(out) / n) for n in names]


def _driver_text() -> str:
    """Where Fast Downward's driver is, found without importing it (``--help`` stays fast)."""
    import importlib.util

    try:
        spec = importlib.util.find_spec("up_fast_downward")
    except (ImportError, ValueError):
        spec = None
    if spec is None or not spec.submodule_search_locations:
        return ("SITE-PACKAGES/up_fast_downward/downward/fast-downward.py (not installed here: "
                "pip install 'secplan[pddl]')")
    return str(Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py")


def _knowledge_arg(p) -> None:
    """``--knowledge`` / ``--knowledge-file FILE``, the same flags as the core commands."""
    from secplan.cli.common import add_knowledge_option

    add_knowledge_option(p)


def _load(args, scene_path: str | None, goal: str | None):
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.scene import load_scene

    onto = load_ontology(args.ontology)
    kn = None
    if args.knowledge is not None:
        kn = load_knowledge(None if args.knowledge == "default" else args.knowledge, ontology=onto)
    if scene_path is None:
        return onto, kn, None, None
    if not Path(scene_path).exists():  # a folder or a device: load_scene says which
        raise InputError(f"SCENE: no such file {scene_path!r}")
    scene = load_scene(scene_path)
    goal = goal or scene.goal
    if not goal:
        raise InputError(f"--goal: {scene_path} has no 'goal:'; give --goal 'ACTION(OBJ, ...)' "
                         "or relations such as 'on(a, b)'")
    return onto, kn, scene, goal


def _export(args) -> int:
    from secplan.atomic import prepare_dir, remove_dirs, write_text

    made = prepare_dir(args.out)  # a bad -o DIR fails before anything is computed or written
    try:
        return _export_into(args, write_text)
    except BaseException:
        remove_dirs(made)
        raise


def _export_into(args, write_text) -> int:
    """The body of ``pddl export`` once ``-o DIR`` is known to be a writable folder."""
    from secplan.pddl.compile import compile_domain, compile_problem, domain_pddl, problem_pddl

    if args.suite:
        return _export_suite(args, write_text)
    if args.domain_only:
        onto, kn, _, _ = _load(args, None, None)
        out = Path(args.out) / "domain.pddl"
        write_text(out, domain_pddl(compile_domain(onto, kn)))
        print(f"wrote {out}")
        return 0
    if not args.scene:
        raise InputError("SCENE: give a scene file (or --domain-only)")
    onto, kn, scene, goal = _load(args, args.scene, args.goal)
    if args.encoding == "grounded":
        from secplan.pddl.grounded import compile_grounded

        gp = compile_grounded(scene, goal, onto, kn)
        d, p = Path(args.out) / "domain.pddl", Path(args.out) / "problem.pddl"
        write_text(d, gp.domain_pddl())
        write_text(p, gp.problem_pddl())
        print(f"wrote {d} and {p} (grounded: {len(gp.actions)} actions, goal {gp.goal_text})")
        return 0
    prob = compile_problem(scene, goal, onto, kn)
    d, p = Path(args.out) / "domain.pddl", Path(args.out) / "problem.pddl"
    dom_text, prob_text = domain_pddl(prob.domain), problem_pddl(prob)
    write_text(d, dom_text)
    write_text(p, prob_text)
    if len(prob.stages) == 1 and prob.target is not None:
        what = f"target {prob.target.name}"
    else:
        what = "goal " + "; ".join(str(st.goal) for st in prob.stages)
    print(f"wrote {d} and {p} ({what}, {len(prob.objects)} objects)")
    return 0


def suite_entries(folder: str) -> list[tuple[str, Path, str, bool]]:
    """The problems of a suite folder (``suite.yaml``): (name, scene file, goal, knowledge)."""
    from secplan.pddl.crosscheck import goal_text
    from secplan.sec import yamlio

    man = Path(folder) / "suite.yaml"
    if not man.is_file():
        _no_manifest(folder, man)
    manifest = yamlio.load_file(man)
    entries = manifest.get("problems", []) if isinstance(manifest, dict) else None
    if not isinstance(entries, list):
        raise InputError("expected a mapping with a 'problems:' list", where=str(man))
    out = []
    for k, e in enumerate(entries):
        if not isinstance(e, dict) or "scene" not in e or "goal" not in e:
            raise InputError(f"problems[{k}]: needs scene: and goal:", where=str(man))
        scene = Path(folder) / str(e["scene"])
        if not scene.is_file():
            raise _suite_scene(scene, k, man)
        out.append((Path(e["scene"]).stem, scene, goal_text(e["goal"], f"problems[{k}].goal"),
                    bool(e.get("knowledge"))))
    return out


def _export_suite(args, write_text) -> int:
    """``pddl export --suite DIR``: one domain for every problem, numbered problem files.

    The domain has a ``goal-<id>`` step for every target action of the suite (each problem
    names its target's objects in its ``target-`` fact), so it does not depend on any one
    problem's goal. Problems with knowledge rules need the rules in the domain: a suite that
    mixes both gets ``domain.pddl`` and ``domain-knowledge.pddl`` (index.txt says which)."""
    from secplan.pddl.compile import compile_domain, compile_problem, domain_pddl, problem_pddl
    from secplan.sec.goal import Goal, GoalSequence, resolve_goal, stages_of
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.scene import load_scene

    onto, kn, _, _ = _load(args, None, None)
    entries = suite_entries(args.suite)
    loaded = []
    for name, path, goal, knowledge in entries:
        scene = load_scene(path)
        g = resolve_goal(scene, goal, onto)
        if isinstance(g, GoalSequence):
            raise InputError(f"--suite: {name} has a stage sequence; a suite domain takes single "
                             "targets and relations (export it on its own)")
        rules = kn if kn is not None else (load_knowledge(ontology=onto) if knowledge else None)
        loaded.append((name, scene, g, rules))
    width = max(2, len(str(len(loaded))))
    out = Path(args.out)
    index = []
    if args.encoding == "grounded":
        from secplan.pddl.grounded import compile_grounded

        for k, (name, scene, g, rules) in enumerate(loaded, 1):
            gp = compile_grounded(scene, g, onto, rules)
            pid = f"p{k:0{width}d}"
            write_text(out / f"{pid}-domain.pddl", gp.domain_pddl())
            write_text(out / f"{pid}.pddl", gp.problem_pddl())
            index.append(f"{pid} {pid}-domain.pddl {name}")
    else:
        ids = sorted({st.action.id for _, _, g, _ in loaded for st in stages_of(g) if isinstance(st, Goal)})
        domains = {}
        for with_rules in sorted({r is not None for *_, r in loaded}):
            rules = next(r for *_, r in loaded if (r is not None) == with_rules)
            fname = "domain-knowledge.pddl" if with_rules and len({r is not None for *_, r in loaded}) > 1 \
                else "domain.pddl"
            dom = compile_domain(onto, rules, goals=ids)
            write_text(out / fname, domain_pddl(dom))
            domains[with_rules] = (fname, dom)
        for k, (name, scene, g, rules) in enumerate(loaded, 1):
            fname, dom = domains[rules is not None]
            pid = f"p{k:0{width}d}"
            write_text(out / f"{pid}.pddl", problem_pddl(compile_problem(scene, g, onto, rules, domain=dom)))
            index.append(f"{pid} {fname} {name}")
    write_text(out / "index.txt", "# problem domain scene\n" + "\n".join(index) + "\n")
    print(f"wrote {len(loaded)} problems to {out} ({args.encoding} encoding; index.txt)")
    return 0


def _validate(args) -> int:
    from secplan.pddl.validate import read_plan_file, simulate_plan

    onto, kn, scene, goal = _load(args, args.scene, args.goal)
    steps = read_plan_file(args.plan)
    try:
        v = simulate_plan(scene, goal, onto, steps, kn)
    except InputError as exc:  # a step naming what the problem lacks: the plan file's fault
        if exc.where is not None or str(exc).startswith("goal"):
            raise
        raise InputError(str(exc), where=args.plan) from None
    if args.json:
        print(json.dumps({"valid": v.valid, "steps": v.steps, "failing_step": v.step,
                          "reason": v.reason}, indent=2))
    else:
        print(v.message())
    return 0 if v.valid else 1


def _suite_scene(scene: Path, k: int, man: Path) -> InputError:
    """Why a suite's ``problems[k].scene`` cannot be read: missing, or what it is instead."""
    if not os.path.lexists(scene):
        return InputError(f"problems[{k}].scene: no such file {str(scene)!r}", where=str(man))
    reason = str(readers.why_not(scene, "a scene file"))[len(str(scene)) + 2:]
    return InputError(f"problems[{k}].scene: {str(scene)!r} {reason}", where=str(man))


def _no_manifest(folder: str, man: Path) -> None:
    """Raise for a ``--suite`` folder whose suite.yaml is missing or not a file."""
    if not os.path.lexists(man):
        raise InputError(f"--suite: {folder} has no suite.yaml (write one with 'secplan suite "
                         "generate')")
    raise readers.why_not(man, "a suite manifest (suite.yaml)")


def _cases(args):
    """The problems of the command line: SCENE files (read here) and a --suite's problems
    (as references: a worker reads each scene file)."""
    from secplan.pddl.batch import CaseRef
    from secplan.pddl.crosscheck import Case, goal_text
    from secplan.sec import yamlio
    from secplan.sec.scene import load_scene_with_data

    cases: list = []
    for path in args.scenes:
        if not Path(path).exists():
            raise InputError(f"SCENE: no such file {path!r}")
        # every strict check of the scene loader here, as in every other command (exit 2,
        # the line of the value): in a task it would be a task error, exit 1
        _, data = load_scene_with_data(path)
        goal = args.goal or data.get("goal")
        if not goal:
            raise InputError(f"--goal: {path} has no 'goal:'")
        cases.append(Case(Path(path).stem, data, goal_text(goal, path), args.knowledge is not None))
    if args.suite:
        man = Path(args.suite) / "suite.yaml"
        if not man.is_file():
            _no_manifest(args.suite, man)
        manifest = yamlio.load_file(man)
        entries = manifest.get("problems", []) if isinstance(manifest, dict) else None
        if not isinstance(entries, list):
            raise InputError("expected a mapping with a 'problems:' list", where=str(man))
        for k, e in enumerate(entries):
            if not isinstance(e, dict) or "scene" not in e or "goal" not in e:
                raise InputError(f"problems[{k}]: needs scene: and goal:", where=str(man))
            scene = Path(args.suite) / str(e["scene"])
            if not scene.is_file():
                raise _suite_scene(scene, k, man)
            cases.append(CaseRef(Path(e["scene"]).stem, str(scene),
                                 goal_text(e["goal"], f"problems[{k}].goal"),
                                 bool(e.get("knowledge")) or args.knowledge is not None))
    if not cases:
        raise InputError("give SCENE files or --suite DIR")
    return cases


def _planner_list(text: str) -> list[str]:
    """``--planners a,b`` as a list; ``none`` is the native planner alone."""
    from secplan.pddl.planners import PLANNERS

    if text.strip().lower() == "none":
        return []
    planners = [p.strip() for p in text.split(",") if p.strip()]
    from secplan.pddl.up_planners import UP_PLANNERS

    known = list(PLANNERS) + list(UP_PLANNERS)
    for p in planners:
        if p not in known:
            raise InputError(f"--planners: unknown planner {p!r}; choose from "
                             f"{', '.join(known)} or none")
    if not planners:
        raise InputError(f"--planners: expected NAME[,NAME...] or none, got {text!r}")
    return planners


def _first(item: tuple) -> int:
    """Sort key: a result's index among the problems given."""
    return item[0]


def _crosscheck(args) -> int:
    from secplan.pddl import crosscheck as cc
    from secplan.pddl.batch import CaseRef, iter_crosscheck
    from secplan.pddl.crosscheck import CaseResult
    from secplan.pddl.report import Summary
    from secplan.scaleout import batch_results

    planners = _planner_list(args.planners)
    if args.top_k is not None and args.top_k < 1:
        raise InputError(f"--top-k: expected a positive number, got {args.top_k}")
    results_file = batch_results(args)
    _load(args, None, None)  # validates --ontology and --knowledge early
    cases = _cases(args)
    kfile = None if args.knowledge in (None, "default") else args.knowledge
    if args.top_k is not None:
        return _topk(args, cases, kfile)
    # the run keeps a summary, the disagreements (for their reproductions) and the failures;
    # every result only for --json (the results file has them all in any case)
    summary = Summary(planners)
    kept: list[tuple[int, CaseResult]] = []
    bad: list[tuple[int, CaseResult]] = []
    failed: list[tuple[int, str, str, str]] = []
    errors: list[tuple[int, CaseResult]] = []
    for i, r in iter_crosscheck(cases, planners, jobs=args.jobs, scheduler=args.scheduler,
                                results=results_file if args.resume is None else None,
                                resume=args.resume, bar=True, overlays=args.ontology or (),
                                knowledge_file=kfile, timeout=args.timeout,
                                encoding=args.encoding,
                                **({"check_up": True} if args.up_check else {})):
        summary.add(r, i)
        if args.json:
            kept.append((i, r))
        if r.verdict == "disagree":
            bad.append((i, r))
        elif r.verdict == "error":
            errors.append((i, r))
        failed += [(i, r.name, p, str(info.get("message", ""))) for p, info in r.planners.items()
                   if info["status"] == "error"]
    bad.sort(key=_first)
    for i, r in bad:
        c = cases[i]
        cc.write_reproduction(c.load() if isinstance(c, CaseRef) else c, r, args.repro)
    if args.json:
        print(cc.results_json([r for _, r in sorted(kept, key=_first)]))
    else:
        summary.print()
        if args.up_check:
            print("native on UP (UP's SequentialPlanValidator): "
                  + ", ".join(f"{summary.native_on_up[v]} {v}"
                              for v in ("valid", "invalid", "fallback", "skipped")
                              if summary.native_on_up[v]))
        for _, r in bad:
            print(f"{r.name}: " + "; ".join(r.problems), file=sys.stderr)
        if bad:
            print(f"reproductions in {args.repro}/", file=sys.stderr)
    # a planner that failed (crashed, unreadable output) decides nothing: that is not "all
    # agree", so it gives exit 1 like a disagreement, with the planner's message on stderr;
    # so does a problem whose task failed (it raised, or killed every worker that ran it)
    for _, name, p, msg in sorted(failed, key=_first):
        print(f"{name}: {p} failed: {' '.join(msg.split())[:300]}", file=sys.stderr)
    for _, r in sorted(errors, key=_first):
        print(f"{r.name}: error: {' '.join(' '.join(r.problems).split())[:300]}", file=sys.stderr)
    return 1 if bad or failed or errors else 0


#: ``report --csv DIR``'s files (pddl/report.py CSV_FILES, spelled out here so that building
#: the parser imports nothing of the report)
_CSV_FILES = ("scores.csv", "coverage_by_family.csv", "expansions.csv", "disagreements.csv",
              "problems.csv")


def _csv_files(args, folder: str) -> list[str]:
    return [str(Path(folder) / f) for f in _CSV_FILES]


def _positive_seconds(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (0 < v < float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text!r}")
    return v


def _report(args) -> int:
    from secplan.atomic import check_writable, prepare_dir, write_text
    from secplan.pddl.crosscheck import results_json
    from secplan.pddl.report import Report, load_records

    if args.html:
        check_writable(args.html)
    if args.cactus:
        check_writable(args.cactus)
    if args.csv:
        prepare_dir(args.csv)
    if args.problems is not None and not Path(args.problems).is_dir():
        if not os.path.lexists(args.problems):
            raise InputError(f"--problems: no such folder {args.problems!r}")
        raise readers.why_not(args.problems, "a folder of problems (--problems)")
    report = Report(load_records(args.results), limit=args.time_limit, problems_dir=args.problems)
    if args.json:
        print(results_json(report.results))
    else:
        report.print()
    if args.html:
        write_text(args.html, report.html(args.results, args.html))
        print(f"wrote {args.html}", file=sys.stderr)
    if args.cactus:
        write_text(args.cactus, report.cactus_file())
        print(f"wrote {args.cactus}", file=sys.stderr)
    if args.csv:
        report.write_csv(args.csv)
        print(f"wrote {len(_CSV_FILES)} CSV files to {args.csv}", file=sys.stderr)
    return 0


def _topk(args, cases, kfile) -> int:
    """``crosscheck --top-k K``: the K best native plans against SymK's top-K."""
    from dataclasses import asdict

    from secplan.pddl.crosscheck import topk_case

    results = [topk_case(c, args.top_k, overlays=args.ontology or (), knowledge_file=kfile,
                         timeout=args.timeout) for c in cases]
    if args.json:
        print(json.dumps([asdict(r) for r in results], indent=2))
    else:
        for r in results:
            print(f"{r.name}: {r.verdict}  native {r.native_lengths} {r.native_costs}  "
                  f"SymK {r.symk_lengths} {r.symk_costs}  {r.message}".rstrip())
        counts = {v: sum(r.verdict == v for r in results) for v in ("agree", "disagree", "undecided")}
        print(f"{counts['agree']} agree, {counts['disagree']} disagree, {counts['undecided']} undecided")
    return 1 if any(r.verdict == "disagree" for r in results) else 0


PROGRESS_OVER = 200  # suites larger than this show a progress bar


def _suite_families(text: str | None) -> tuple[str, ...] | None:
    """``--family a,b`` as a tuple of known family names (None: the default cycle)."""
    from secplan.sec.generate import ALL_FAMILIES

    from secplan.errors import suggest

    if text is None:
        return None
    names = [f.strip() for f in text.split(",")]
    if not any(names) or not all(names):
        raise InputError(f"--family: expected NAME[,NAME...], got {text!r}")
    known = ALL_FAMILIES
    for name in names:
        if name not in known:
            raise InputError(f"--family: unknown family {name!r}" + suggest(name, list(known))
                             + f"; choose from {', '.join(known)}")
    return tuple(names)


def _suite_objects(text: str | None) -> tuple[int, int] | None:
    """``--objects 10-40`` (or ``12``) as (low, high); None when not given."""
    if text is None:
        return None
    parts = text.split("-")
    try:
        if len(parts) not in (1, 2):
            raise ValueError
        low, high = int(parts[0]), int(parts[-1])
    except ValueError:
        raise InputError(f"--objects: expected LOW-HIGH or N, e.g. 10-40, got {text!r}") from None
    if low > high:
        raise InputError(f"--objects: {low} is above {high}; write LOW-HIGH")
    return low, high


def _suite_generate(args) -> int:
    from secplan.sec.generate import FAMILIES, object_range


    if args.n < 1:
        raise InputError(f"--n: expected a positive number, got {args.n}")
    if args.max_objects is not None and not 3 <= args.max_objects <= 16:
        raise InputError(f"--max-objects: expected 3..16, got {args.max_objects}")
    families = _suite_families(args.family)
    objects = _suite_objects(args.objects)
    if objects is not None and args.max_objects is not None:
        raise InputError("--objects: give --objects or --max-objects, not both")
    if objects is not None:
        for family in dict.fromkeys(families or FAMILIES):
            low, high = object_range(family)
            if objects[1] < low or objects[0] > high:
                raise InputError(f"--objects: {family} takes {low}-{high} objects, not "
                                 f"{args.objects}" + ("" if families else
                                                      " (choose scale families with --family)"))
    max_objects = 16 if args.max_objects is None else args.max_objects

    from secplan.atomic import prepare_dir
    from secplan.pddl.batch import write_suite_streaming
    from secplan.scaleout import check_scheduler

    check_scheduler(args.scheduler, args.jobs)
    prepare_dir(args.out)
    kwargs = {"max_objects": max_objects, "families": families, "objects": objects,
              "scheduler": args.scheduler, "jobs": args.jobs}
    if args.n > PROGRESS_OVER:
        from secplan.progress import counter

        with counter("writing problems", args.n) as advance:
            count = write_suite_streaming(args.n, args.seed, args.out, advance=advance, **kwargs)
    else:
        count = write_suite_streaming(args.n, args.seed, args.out, **kwargs)
    print(f"wrote {count} problems and suite.yaml to {args.out}")
    return 0
