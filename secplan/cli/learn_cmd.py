"""``secplan learn TRACES -o learned.yaml [--compare]``: the ontology learned from play."""

from __future__ import annotations

import argparse
import json

from secplan.cli.common import formatter

EXAMPLES = """\
examples:
  secplan play --episodes 200 --seed 7 -o traces/          # robot plugin: record play
  secplan learn traces/ -o learned.yaml                    # templates, conditions -> ontology
  secplan learn traces/episodes.jsonl --compare            # cell by cell vs the shipped one
  secplan ontology lint --ontology-base learned.yaml       # the learned ontology alone
  secplan plan examples/board_onto_plate.yaml --ontology-base learned.yaml

exit status: 0 learned, 2 bad input (a trace line that is not a play episode names file:line).
"""


def register(subparsers, common) -> None:
    """Add ``secplan learn``."""
    from secplan.outputs import add_output

    p = subparsers.add_parser(
        "learn", parents=[common], help="learn SEC templates and conditions from play traces",
        description="Cut play traces into action instances (hand contact on -> off), group "
        "them into SEC templates named with the matcher, learn preconditions (only what held "
        "before every successful instance) and effects, and write a complete ontology that "
        "stands in place of the shipped one (--ontology-base; docs/learning.md).",
        epilog=EXAMPLES, formatter_class=formatter())
    p.add_argument("traces", nargs="+", metavar="TRACES",
                   help="trace files (JSONL from 'secplan play') or folders holding them")
    add_output(p, "-o", "--output", metavar="FILE", help="write the learned ontology (YAML)")
    p.add_argument("--compare", action="store_true",
                   help="print, cell by cell, where the learned ontology differs from the "
                   "shipped one (or from --ontology-base)")
    p.add_argument("--json", action="store_true", help="machine-readable summary")
    p.set_defaults(func=learn_command)


def summary(res, reference) -> dict:
    """Templates (cluster table), what was left out and the comparison."""
    from secplan.sec.learn.compare import diff

    rows = []
    for t in res.templates:
        c = res.conditions[t.name]
        rows.append({"template": t.name, "instances": t.size, "agree": t.agree,
                     "program": " ".join(t.program), "failed_attempts": c.failures,
                     "unexplained_failures": c.unexplained})
    return {"instances": res.instances, "failed_attempts": res.failed,
            "templates": rows, "left_out": res.left_out,
            "differences": [vars(c) for c in diff(reference, res.ontology())]}


def learn_command(args: argparse.Namespace) -> int:
    from secplan.atomic import write_text
    from secplan.cli.common import ontology_from
    from secplan.sec.learn.model import learn
    from secplan.sec.learn.traces import instances, read_traces

    reference = ontology_from(args)  # names the templates; a bad overlay stops here
    episodes = read_traces(args.traces)
    res = learn(list(instances(episodes)), reference)
    if args.output:
        write_text(args.output, res.yaml_text(", ".join(args.traces)))
    out = summary(res, reference)
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"{res.instances} successful instance(s), {res.failed} failed attempt(s), "
          f"{len(res.templates)} template(s), {len(res.entries)} action(s) written"
          + (f" to {args.output}" if args.output else ""))
    print(f"  {'template':<22} {'inst':>5} {'agree':>5} {'failed':>6} {'unexpl':>6}")
    for r in out["templates"]:
        print(f"  {r['template']:<22} {r['instances']:>5} {r['agree']:>5} "
              f"{r['failed_attempts']:>6} {r['unexplained_failures']:>6}")
    for name, why in res.left_out.items():
        print(f"  left out {name}: {why}")
    if args.compare:
        print(f"differences from the shipped ontology ({len(out['differences'])} cell(s)):")
        for d in out["differences"]:
            print(f"  {d['action']}.{d['field']}: shipped {d['shipped']}, learned {d['learned']}")
    return 0
