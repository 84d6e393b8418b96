"""``secplan ontology lint|show|table|list|diff|schema``."""

from __future__ import annotations

import argparse

from secplan.cli.common import emit_json, formatter, ontology_from

EXAMPLES = """\
examples:
  secplan ontology list
  secplan ontology show put_on_top
  secplan ontology show "pick and place" --json
  secplan ontology table --markdown
  secplan ontology lint                      # the built-in ontology
  secplan ontology lint my_actions.yaml      # an overlay, merged onto the built-in
  secplan ontology diff my_actions.yaml      # what the overlay changes, field by field
  secplan ontology diff base.yaml mine.yaml --json
  secplan ontology schema                    # path of the actions JSON Schema for editors
  secplan ontology schema --print scene      # the scene-file schema itself
"""
DIFF_EXAMPLES = """\
examples:
  secplan ontology diff mine.yaml                 # built-in -> built-in + mine.yaml
  secplan ontology diff base.yaml mine.yaml       # built-in + base -> built-in + base + mine
  secplan ontology diff mine.yaml --json
output: '+ ID (N)' an added action, '- ID (N)' a removed one, '~ ID (N)' a changed one with
  one line per field that differs, 'FIELD: OLD -> NEW' ((none): absent on that side);
  roles, sec and structure_pre are compared key by key, as overlays merge them.
"""


def register(sub, common) -> None:
    p = sub.add_parser("ontology", help="inspect and lint the action ontology",
                       description="Inspect, tabulate and lint the YAML action ontology.",
                       epilog=EXAMPLES, formatter_class=formatter())
    osub = p.add_subparsers(dest="ontology_command", metavar="SUBCOMMAND")
    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])

    lint = osub.add_parser("lint", parents=[common], help="validate ontology files",
                           description="Validate ontology files against the JSON Schema and "
                           "cross-check every SEC template (roles, keyframes, flags, and that "
                           "main's structure after the last keyframe is one Table 3.4 allows). "
                           "Each FILE is merged onto the built-in ontology. Exit 0 clean, 1 "
                           "problems found, 2 unreadable input.",
                           epilog=EXAMPLES, formatter_class=formatter())
    lint.add_argument("files", nargs="*", metavar="FILE",
                      help="ontology files to lint, each merged onto the built-in one "
                      "(default: the built-in ontology itself)")
    lint.add_argument("--json", action="store_true", help="machine-readable report")
    lint.set_defaults(func=_lint)

    show = osub.add_parser("show", parents=[common], help="one action in full",
                           epilog=EXAMPLES, formatter_class=formatter())
    show.add_argument("action", metavar="ID", help="action id, thesis name or alias")
    show.add_argument("--json", action="store_true", help="the action as JSON")
    show.set_defaults(func=_show)

    table = osub.add_parser("table", parents=[common], help="thesis-style pre/post tables",
                            description="The structure preconditions (Table 3.3) and "
                            "postconditions (Table 3.4) of every action: X allowed, - not "
                            "allowed, n not applicable.", epilog=EXAMPLES,
                            formatter_class=formatter())
    table.add_argument("--markdown", action="store_true", help="markdown instead of text")
    table.set_defaults(func=_table)

    lst = osub.add_parser("list", parents=[common], help="all actions, one per line",
                          epilog=EXAMPLES, formatter_class=formatter())
    lst.add_argument("--json", action="store_true", help="the list as JSON")
    lst.set_defaults(func=_list)

    diff = osub.add_parser("diff", parents=[common], help="what an overlay changes, action by action",
                           description="Compare the ontology without and with OVERLAY, action "
                           "by action and field by field: added, removed and changed actions, "
                           "each changed field with its old and new value. With BASE the "
                           "comparison is built-in + BASE against built-in + BASE + OVERLAY; "
                           "--ontology files are part of both sides. Values are compared as "
                           "loaded (yes/true alike, defaults filled in). Exit 0, 2 unreadable "
                           "input; check the result with 'secplan ontology lint'.",
                           epilog=DIFF_EXAMPLES, formatter_class=formatter())
    diff.add_argument("files", nargs="+", metavar="[BASE] OVERLAY",
                      help="the overlay (YAML ontology file), optionally after a base overlay")
    diff.add_argument("--json", action="store_true", help="machine-readable result")
    diff.set_defaults(func=_diff)

    schema = osub.add_parser("schema", help="the JSON Schemas for editors: path or --print",
                             description="Print the path of a JSON Schema shipped with "
                             "secplan (default: the action ontology's), or with --print the "
                             "schema itself. Editors with yaml-language-server (VS Code's YAML "
                             "extension and others) show each field's description as hover "
                             "help and check the file while it is typed: put "
                             "'# yaml-language-server: $schema=PATH' on the first line.",
                             epilog=EXAMPLES, formatter_class=formatter())
    schema.add_argument("kind", nargs="?", choices=SCHEMA_KINDS, default="actions",
                        help="actions (ontology files, the default), scene (scene files) or "
                        "knowledge (knowledge rule files)")
    schema.add_argument("--print", action="store_true", dest="print_schema",
                        help="print the schema instead of its path")
    schema.set_defaults(func=_schema)


def _lint(args: argparse.Namespace) -> int:
    from secplan.sec.lint import lint_files

    report = lint_files(args.files, base_overlays=args.ontology or [],
                        base=getattr(args, "ontology_base", None))
    if args.json:
        emit_json(report)
    else:
        for item in report["files"]:
            if item["problems"]:
                for prob in item["problems"]:
                    print(f"{prob['where']}: {prob['message']}")
                print(f"{item['file']}: {len(item['problems'])} problem(s)")
            else:
                print(f"{item['file']}: {item['actions']} actions, no problems")
    return 1 if any(i["problems"] for i in report["files"]) else 0


def _show(args: argparse.Namespace) -> int:
    onto = ontology_from(args)
    a = onto.get(args.action)
    if args.json:
        emit_json(action_json(a))
        return 0
    print(f"{a.number}. {a.name}  [{a.id}]  {a.signature()}")
    print(f"   type {a.type}, goal {a.goal}, category {a.category}")
    if a.aliases:
        print(f"   aliases: {', '.join(a.aliases)}")
    if a.example:
        print(f"   example: {a.example}")
    print("   roles: " + ", ".join(f"{r}={b.kind}" + (f"({b.of})" if b.of else "")
                                  for r, b in a.roles.items()))
    print(f"   SEC template ({a.keyframes} keyframes; first = layer-1 precondition, last = effect):")
    width = max(len(f"{r.a}-{r.b}") for r in a.rows)
    for r in a.rows:
        print(f"     {r.a + '-' + r.b:<{width}}  {' '.join(r.symbols)}")
    for role, allowed in a.structure_pre.items():
        print(f"   structure pre  {role:<10} {_marks(allowed)}")
    print(f"   structure post {'main':<10} {_marks(a.structure_post)}")
    for x, y in a.same_support:
        print(f"   same support   {x} and {y} rest on a common object (a push moves along it)")
    if a.role_aliases:
        print("   deprecated role names: " + ", ".join(f"{o} -> {n}" for o, n in a.role_aliases.items()))
    print(f"   changes_structure={a.changes_structure} intermediate={a.intermediate} "
          f"needs_knowledge={a.needs_knowledge}")
    print("   primitives: " + "; ".join(str(p) for p in a.primitives))
    print(f"   defined at {a.source}")
    return 0


def action_json(a) -> dict:
    """An action for ``--json``: the diff's field view (one owner: ``sec.ontology_diff``),
    with the id first and structures as lists of numbers rather than yes/no marks."""
    from secplan.sec.ontology_diff import action_fields

    out = {"id": a.id, **action_fields(a)}
    out["structure_pre"] = {r: sorted(v) for r, v in a.structure_pre.items()}
    out["structure_post"] = sorted(a.structure_post)
    return out


def _marks(allowed: frozenset[int] | None) -> str:
    if allowed is None:
        return "n n n"
    return " ".join("X" if k in allowed else "-" for k in (1, 2, 3))


def table_rows(onto) -> list[list[str]]:
    rows = []
    for a in onto:
        sec_role = next((r for r in a.args[1:] if r in a.structure_pre), None)
        rows.append([str(a.number), a.name, a.id, _marks(a.structure_pre.get("main")),
                     f"{_marks(a.structure_pre.get(sec_role))}" + (f" ({sec_role})" if sec_role else ""),
                     _marks(a.structure_post)])
    return rows


def _table(args: argparse.Namespace) -> int:
    onto = ontology_from(args)
    head = ["Nr", "Name", "id", "pre main 1 2 3", "pre secondary 1 2 3", "post main 1 2 3"]
    rows = table_rows(onto)
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "|".join("---" for _ in head) + "|")
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
        print("  ".join(h.ljust(w) for h, w in zip(head, widths)))
        print("  ".join("-" * w for w in widths))
        for r in rows:
            print("  ".join(c.ljust(w) for c, w in zip(r, widths)))
        print("\nX allowed, - not allowed, n not applicable (Tables 3.3 and 3.4).")
    return 0


def _list(args: argparse.Namespace) -> int:
    onto = ontology_from(args)
    if args.json:
        emit_json([{"id": a.id, "number": a.number, "name": a.name, "args": list(a.args),
                    "intermediate": a.intermediate} for a in onto])
        return 0
    for a in onto:
        flag = "*" if a.intermediate else " "
        print(f"{a.number:>3} {flag} {a.signature():<42} {a.name}")
    print("\n* = expanded as an intermediate planning step")
    return 0


def _diff(args: argparse.Namespace) -> int:
    from secplan.errors import InputError
    from secplan.sec.ontology import load_ontology
    from secplan.sec.ontology_diff import diff_ontologies, show

    if len(args.files) > 2:
        raise InputError(f"ontology diff: give [BASE] OVERLAY, got {len(args.files)} files")
    common = list(args.ontology or [])
    *base, overlay = args.files
    old = load_ontology(common + base, strict=False)
    new = load_ontology(common + base + [overlay], strict=False)
    changes = diff_ontologies(old, new)
    if args.json:
        emit_json({"old": list(old.sources), "new": list(new.sources), "actions": changes,
                   "summary": {k: sum(c["change"] == k for c in changes)
                               for k in ("added", "changed", "removed")}})
        return 0
    sign = {"added": "+", "removed": "-", "changed": "~"}
    for c in changes:
        print(f"{sign[c['change']]} {c['id']} ({c['number']}) {c['change']}"
              + (f" at {c['source']}" if c["change"] != "removed" else ""))
        for f in c["fields"]:
            print(f"    {f['field']}: {show(f['old'])} -> {show(f['new'])}")
    counts = {k: sum(c["change"] == k for c in changes) for k in ("added", "changed", "removed")}
    print(f"{overlay}: {counts['added']} added, {counts['changed']} changed, "
          f"{counts['removed']} removed action(s)")
    return 0


SCHEMA_KINDS = ("actions", "scene", "knowledge")


def _schema(args: argparse.Namespace) -> int:
    from secplan.sec.schemas import schema_path

    path = schema_path(args.kind)
    if args.print_schema:
        print(path.read_text(encoding="utf-8"), end="")
    else:
        print(path)
    return 0
