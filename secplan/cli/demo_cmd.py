"""``secplan demo``: the four planning scenarios of thesis Sec. 3.3.3."""

from __future__ import annotations

import argparse
from importlib import resources

from secplan.cli.common import emit_json, formatter

SCENARIOS = (
    ("push_apple_to_pedestal.yaml", False),
    ("board_onto_plate.yaml", False),
    ("pour_into_bowl.yaml", False),
    ("cut_cucumber.yaml", False),
    ("cut_cucumber.yaml", True),
)


def register(sub, common) -> None:
    p = sub.add_parser("demo", parents=[common], help="plan the four thesis scenarios",
                       description="Plan the four scenarios of thesis Sec. 3.3.3 (the cucumber "
                       "twice: on the SEC level and with knowledge rules) and print each plan.",
                       epilog="example:\n  secplan demo\n  secplan demo --json",
                       formatter_class=formatter())
    p.add_argument("--json", action="store_true", help="the results as JSON, one entry per scenario")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from secplan.cli.common import ontology_from
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene

    onto = ontology_from(args)
    rules = load_knowledge(ontology=onto)
    results = []
    folder = resources.files("secplan.examples")
    ok = True
    for fname, use_rules in SCENARIOS:
        with resources.as_file(folder.joinpath(fname)) as path:
            scene = load_scene(path)
        r = plan(scene, scene.goal, onto, knowledge=rules if use_rules else None)
        ok &= r.solved
        results.append((scene, use_rules, r))
    if args.json:
        emit_json([{"scenario": s.name, "knowledge": k, **r.to_json()} for s, k, r in results])
        return 0 if ok else 1
    for scene, use_rules, r in results:
        tag = " (with knowledge rules)" if use_rules else ""
        print(f"{scene.name}{tag}: goal {r.goal}")
        if r.solved:
            for i, step in enumerate(r.plan, 1):
                print(f"  {i}. {step.label()}")
        else:
            print(f"  no plan ({r.status}{': ' + r.limit if r.limit else ''})")
        print(f"  [{r.expanded} states expanded, {r.seconds * 1000:.1f} ms]")
    return 0 if ok else 1
