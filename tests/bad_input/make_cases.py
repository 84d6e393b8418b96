"""Write the bad-input corpus: ``python tests/bad_input/make_cases.py`` (re-creates cases/).

The cases are generated systematically - every output flag with every kind of unwritable
path, every YAML loader with every kind of unreadable document, every scene field with wrong
types and values, every flag with bad values, every point-cloud format truncated, inflated and
garbled - and committed, so that the corpus is plain files a reader can run by hand
(``cd tests/bad_input/cases/NAME && secplan ARGV...``). Edit this script, not the folders.
"""

from __future__ import annotations

import shutil
import struct
from pathlib import Path

import numpy as np
import yaml

HERE = Path(__file__).parent
CASES = HERE / "cases"
EX = "{examples}"
BOARD = f"{EX}/board_onto_plate.yaml"
CUC = f"{EX}/cut_cucumber.yaml"

SCENE = """\
objects: [table, red_apple, green_apple, cutting_board, plate]
supports: [table]
relations: ["red_apple on cutting_board", "green_apple on cutting_board", "cutting_board on table", "plate on table"]
goal: put_on_top(cutting_board, plate)
"""
PLAN = "(put_on_top red_apple table)\n(put_on_top green_apple table)\n(goal-put_on_top cutting_board plate)\n"
ALL: list[tuple[str, dict]] = []


def case(name: str, argv: list, message: str, exit: int = 2, files: dict | None = None,
         env: dict | None = None) -> None:
    """Register one case: its argv, expected exit code, message regex, input files and the
    environment it runs with (read limits: ``SECPLAN_MAX_*``)."""
    ALL.append((name, {"argv": [str(a) for a in argv], "exit": exit, "message": message,
                       "files": files or {}, "env": env or {}}))


def bomb(prefix: str = "", indent: str = "  ") -> str:
    """A billion-laughs document fragment: 99 references, 9^12 nodes once expanded."""
    lines = [f"{indent}l0: &a0 [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 12):
        lines.append(f"{indent}l{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    return prefix + "\n".join(lines) + "\n"


def ply_binary(n: int = 60, seed: int = 0) -> bytes:
    pts = np.random.default_rng(seed).random((n, 3)).astype("<f4")
    head = ("ply\nformat binary_little_endian 1.0\n"
            f"element vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n")
    return head.encode() + pts.tobytes()


def ply_ascii(n: int = 30, seed: int = 0) -> str:
    pts = np.random.default_rng(seed).random((n, 3))
    head = ("ply\nformat ascii 1.0\n"
            f"element vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n")
    return head + "".join(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in pts)


def pcd(n: int = 30, data: str = "ascii", seed: int = 0) -> bytes:
    pts = np.random.default_rng(seed).random((n, 3))
    head = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
            f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n").encode()
    if data == "ascii":
        return head + "".join(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in pts).encode()
    return head + pts.astype("<f4").tobytes()


def re_escape(text: str) -> str:
    """``text`` as a regular expression that matches it literally."""
    import re

    return re.escape(text)


def png_header(width: int, height: int) -> bytes:
    """The signature and IHDR chunk of a PNG promising ``width`` x ``height`` (no pixels)."""
    import zlib

    chunk = b"IHDR" + struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + chunk
            + struct.pack(">I", zlib.crc32(chunk)))


def png(width: int, height: int) -> bytes:
    """A real 8-bit grey PNG of ``width`` x ``height`` (a gradient)."""
    import zlib

    rows = b"".join(b"\x00" + bytes((x + y) % 256 for x in range(width)) for y in range(height))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    return (png_header(width, height) + chunk(b"IDAT", zlib.compress(rows))
            + chunk(b"IEND", b""))


def jpeg_header(width: int, height: int) -> bytes:
    """SOI, an APP0 segment and a SOF0 frame header promising ``width`` x ``height``."""
    app0 = b"\xff\xe0" + struct.pack(">H", 16) + b"JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00"
    return (b"\xff\xd8" + app0 + b"\xff\xc0" + struct.pack(">HBHHB", 11, 8, height, width, 1)
            + b"\x01\x11\x00")


def other_ply() -> bytes:
    return ply_binary(60, seed=1)


# ---------------------------------------------------------------- unwritable output paths
BAD_PATHS = {
    "sys": ("/sys/secplan-out/x", r"/sys/secplan-out"),
    "under_file": ("input.txt/x", r"input\.txt/x.*is a file"),
    "proc": ("/proc/secplan/x", r"/proc/secplan"),
}
for kind, (path, rx) in BAD_PATHS.items():
    files = {"input.txt": "not a folder\n"}
    case(f"out_plan_render_{kind}", ["plan", BOARD, "--render", path + ".svg", "-q"], rx, files=files)
    case(f"out_pddl_export_{kind}", ["pddl", "export", BOARD, "-o", path], rx, files=files)
    case(f"out_pddl_domain_only_{kind}", ["pddl", "export", "--domain-only", "-o", path], rx, files=files)
    case(f"out_suite_generate_{kind}", ["suite", "generate", "--n", "2", "-o", path], rx, files=files)
    case(f"out_perceive_{kind}", ["perceive", "clouds", "-o", path + ".yaml"], rx,
         files={**files, "clouds/a.ply": ply_binary(), "clouds/b.ply": other_ply()})
    case(f"out_epf_{kind}", ["epf", "img.csv", "-o", path + ".csv"], rx,
         files={**files, "img.csv": "".join(",".join(str((i * j) % 7) for j in range(24)) + "\n" for i in range(24))})
    case(f"out_run_record_{kind}", ["run", BOARD, "--record", path], rx, files=files)
    case(f"out_synth_{kind}", ["geometry", "synth", path], rx, files=files)
case("out_pddl_export_onto_a_file", ["pddl", "export", BOARD, "-o", "input.txt"],
     r"input\.txt.*not a folder", files={"input.txt": "x\n"})
case("out_render_is_a_folder", ["plan", BOARD, "--render", "folder.svg", "-q"], r"folder\.svg.*is a folder",
     files={"folder.svg/keep.txt": "x\n"})
case("out_perceive_is_a_folder", ["perceive", "clouds", "-o", "clouds"], r"clouds.*is a folder",
     files={"clouds/a.ply": ply_binary(), "clouds/b.ply": other_ply()})
case("out_bad_scene_leaves_no_folder", ["pddl", "export", "scene.yaml", "-o", "out/deeper"],
     r"scene\.yaml", files={"scene.yaml": "objects: 3\n"})

# ---------------------------------------------------------------- YAML documents, every loader
YAML_DOCS = {
    "bomb": (None, r"expands to more than 1000000 nodes"),
    "recursive_alias": ("a: &x [1, *x]\n", r":1:\d+: invalid YAML: recursive alias"),
    "deep_nesting": ("a: " + "[" * 20000 + "]" * 20000 + "\n", r"nested too deeply|invalid YAML"),
    "binary": (b"\x7fELF\x02\x01\x01\x00\x00\x00" + bytes(range(256)), r"binary file|not a UTF-8"),
    "latin1": ("objects: [caf\xe9]\n".encode("latin-1"), r"not a UTF-8 text file"),
    "tab_indent": ("a:\n\t- b\n", r":2:1: invalid YAML"),
    "unclosed_bracket": ("a: [1, 2\nb: 3\n", r":\d+:\d+: invalid YAML"),
    "undefined_alias": ("a: *nothing\n", r":1:4: invalid YAML"),
    "python_tag": ("a: !!python/object/apply:os.system [ls]\n", r":1:4: invalid YAML"),
    "two_documents": ("a: 1\n---\nb: 2\n", r"invalid YAML"),
    "a_list": ("- 1\n- 2\n", r"mapping"),
    "a_scalar": ("hello\n", r"mapping"),
    "empty": ("", r"empty|mapping"),
    "folder": ({"keep.txt": "x"}, r"is a folder"),
}


def loader_files(fname: str, doc) -> dict:
    if isinstance(doc, dict):
        return {f"{fname}/{k}": v for k, v in doc.items()}
    return {fname: doc}


for kind, (doc, rx) in YAML_DOCS.items():
    scene_doc = ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\ndescription:\n"
                 + bomb()) if doc is None else doc
    case(f"yaml_scene_{kind}", ["plan", "scene.yaml", "--goal", "push(a)", "-q"], r"scene\.yaml.*" + rx,
         files=loader_files("scene.yaml", scene_doc))
    onto_doc = ("actions:\n  - id: push\n    example:\n" + bomb(indent="      ")) if doc is None else doc
    case(f"yaml_ontology_{kind}", ["plan", BOARD, "--ontology", "mine.yaml", "-q"], r"mine\.yaml.*" + rx,
         files=loader_files("mine.yaml", onto_doc))
    know_doc = ("rules: []\nnotes:\n" + bomb()) if doc is None else doc
    case(f"yaml_knowledge_{kind}", ["plan", CUC, "--knowledge-file", "rules.yaml", "-q"],
         r"rules\.yaml.*" + rx, files=loader_files("rules.yaml", know_doc))
for kind in ("bomb", "binary", "empty", "folder", "tab_indent"):
    doc, rx = YAML_DOCS[kind]
    onto_doc = ("actions:\n  - id: push\n    example:\n" + bomb(indent="      ")) if doc is None else doc
    case(f"lint_unreadable_{kind}", ["ontology", "lint", "mine.yaml"], r"mine\.yaml.*" + rx,
         files=loader_files("mine.yaml", onto_doc))
case("lint_missing_file", ["ontology", "lint", "nothing.yaml"], r"nothing\.yaml: no such file")

# ---------------------------------------------------------------- scene fields
SCENE_FIELDS = {
    "objects_number": ("objects: 3\nsupports: [table]\n", r"objects"),
    "objects_empty": ("objects: []\nsupports: []\n", r"objects"),
    "objects_duplicate": ("objects: [table, a, a]\nsupports: [table]\nrelations: ['a on table']\n", r"objects: duplicate"),
    "objects_not_strings": ("objects: [table, 3]\nsupports: [table]\n", r"objects"),
    "objects_bad_name": ("objects: [table, 'a b']\nsupports: [table]\n", r"objects: invalid object name"),
    "objects_mapping": ("objects: {a: 1}\nsupports: [table]\n", r"objects"),
    "objects_bool_name": ("objects: [table, yes]\nsupports: [table]\n", r"objects"),
    "supports_unknown": ("objects: [table, a]\nsupports: [floor]\nrelations: ['a on table']\n", r"supports\[0\]: unknown object 'floor'"),
    "supports_string": ("objects: [table, a]\nsupports: table\nrelations: ['a on table']\n", r"supports"),
    "supports_empty": ("objects: [table, a]\nsupports: []\nrelations: ['a on table']\n", r"supports"),
    "unknown_field": ("objects: [table, a]\nsupports: [table]\nrelation: ['a on table']\n", r"unknown field 'relation'.*did you mean 'relations'"),
    "sem_and_relations": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nsem: [[0, T], [T, 1]]\n", r"not both"),
    "sem_not_square": ("objects: [table, a]\nsupports: [table]\nsem: [[0, T]]\n", r"sem"),
    "sem_short_row": ("objects: [table, a]\nsupports: [table]\nsem: [[0, T], [T]]\n", r"sem row 1"),
    "sem_bad_symbol": ("objects: [table, a]\nsupports: [table]\nsem: [[0, X], [X, 1]]\n", r"sem\[0\]\[1\]: expected T, N or A"),
    "sem_bad_diagonal": ("objects: [table, a]\nsupports: [table]\nsem: [[5, T], [T, 1]]\n", r"sem\[0\]\[0\]"),
    "sem_asymmetric": ("objects: [table, a]\nsupports: [table]\nsem: [[0, T], [N, 1]]\n", r"sem: not symmetric at \[0\]\[1\]"),
    "sem_string": ("objects: [table, a]\nsupports: [table]\nsem: TTT\n", r"sem"),
    "relations_string": ("objects: [table, a]\nsupports: [table]\nrelations: 'a on table'\n", r"relations"),
    "relations_bad_word": ("objects: [table, a]\nsupports: [table]\nrelations: ['a under table']\n", r"relations\[0\]: cannot read 'a under table'"),
    "relations_unknown_object": ("objects: [table, a]\nsupports: [table]\nrelations: ['b on table']\n", r"relations\[0\]: unknown object 'b'"),
    "relations_self": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on a']\n", r"relations\[0\]: 'a' cannot rest on itself"),
    "relations_number": ("objects: [table, a]\nsupports: [table]\nrelations: [3]\n", r"relations\[0\]: expected a string"),
    "relations_bare_on_key": ("objects: [table, a]\nsupports: [table]\nrelations: [{a: on}]\n", r"relations"),
    "relations_support_on": ("objects: [table, shelf, a]\nsupports: [table, shelf]\nrelations: ['shelf on table', 'a on shelf']\n", r"support 'shelf' cannot rest on"),
    "contains_list": ("objects: [table, jug]\nsupports: [table]\nrelations: ['jug on table']\ncontains: [milk]\n", r"contains"),
    "contains_self": ("objects: [table, jug]\nsupports: [table]\nrelations: ['jug on table']\ncontains: {jug: jug}\n", r"contains"),
    "contains_unknown_holder": ("objects: [table, jug]\nsupports: [table]\nrelations: ['jug on table']\ncontains: {cup: milk}\n", r"contains"),
    "kinds_list": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nkinds: [fruit]\n", r"kinds"),
    "kinds_empty_kind": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nkinds: {a: ''}\n", r"kinds: kind of 'a'"),
    "kinds_unknown_object": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nkinds: {b: fruit}\n", r"kinds"),
    "goal_number": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\ngoal: 3\n", r"goal"),
    "goal_mapping": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\ngoal: {push: a}\n", r"goal"),
    "goal_unknown_action": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\ngoal: shove(a)\n", r"goal"),
    "goal_unknown_object": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\ngoal: push(b)\n", r"goal.*unknown object 'b'"),
    "positions_bad": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\npositions: {a: [1, 2]}\n", r"positions\.a: expected three numbers"),
    "positions_unknown": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\npositions: {b: [1, 2, 3]}\n", r"positions: unknown object 'b'"),
    "sizes_list": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nsizes: [1, 2, 3]\n", r"sizes"),
    "esec_not_list": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nesec: {a: b}\n", r"esec"),
    "esec_missing_b": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nesec: [{a: a}]\n", r"esec\[0\]"),
    "absent_unknown": ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nabsent: [b]\n", r"absent"),
    "absent_touching": ("objects: [table, a, b]\nsupports: [table]\nrelations: ['a on table', 'b on a']\nabsent: [b]\n", r"absent"),
}
for kind, (text, rx) in SCENE_FIELDS.items():
    goal = [] if kind.startswith("goal_") else ["--goal", "on(a, table)"]
    case(f"scene_{kind}", ["plan", "scene.yaml", *goal, "-q"], r"scene\.yaml.*" + rx,
         files={"scene.yaml": text})
for cmd in (["scene", "show"], ["affordance"], ["pddl", "export"], ["run"]):
    extra = {"affordance": ["--main", "a"], "export": ["-o", "out"]}.get(cmd[-1], [])
    for kind in ("objects_number", "sem_bad_symbol", "relations_unknown_object", "unknown_field"):
        text, rx = SCENE_FIELDS[kind]
        case(f"scene_{'_'.join(cmd)}_{kind}", [*cmd, "scene.yaml", *extra], r"scene\.yaml.*" + rx,
             files={"scene.yaml": text})
case("scene_missing", ["plan", "nothing.yaml"], r"nothing\.yaml")
case("scene_folder", ["plan", "folder"], r"folder.*is a folder", files={"folder/x.yaml": SCENE})

# ---------------------------------------------------------------- knowledge rule fields
KNOWLEDGE = {
    "not_a_list": ("rules: {a: 1}\n", r"rules\.yaml:1:8: a knowledge file must be a mapping with a 'rules' list"),
    "rule_scalar": ("rules: [3]\n", r"rules\.yaml:1:9: rules\[0\] must be a mapping"),
    "id_number": ("rules:\n  - id: 3\n    actions: [cut]\n    kind: [x]\n", r"rules\.yaml:2:5: rules\[0\]\.id must be a string"),
    "unknown_action": ("rules:\n  - id: r\n    actions: [cutt]\n    kind: [x]\n", r"rules\.yaml:3:5: rule r: actions: unknown action 'cutt' \(did you mean 'cut'\?\)"),
    "misspelt_field": ("rules:\n  - id: r\n    actons: [cut]\n", r"rules\.yaml:3:5: rule r: unknown field 'actons' \(did you mean 'actions'\?\)"),
    "unknown_role": ("rules:\n  - id: r\n    actions: [cut]\n    kind: [x]\n    role: tol\n", r"rules\.yaml:5:5: rule r: action cut has no role 'tol' \(did you mean 'tool'\?\)"),
    "two_conditions": ("rules:\n  - id: r\n    actions: [cut]\n    kind: [x]\n    rests_on_kind: [y]\n", r"rules\.yaml:2:5: rule r: give exactly one of"),
    "no_condition": ("rules:\n  - id: r\n    actions: [cut]\n", r"rules\.yaml:2:5: rule r: give exactly one of"),
    "empty_actions": ("rules:\n  - id: r\n    actions: []\n    kind: [x]\n", r"rules\.yaml:3:5: rule r: 'actions' must be a non-empty list"),
    "kind_mapping": ("rules:\n  - id: r\n    actions: [cut]\n    kind: {a: b}\n", r"rules\.yaml:4:5: rule r: kind must be a kind or a list of kinds"),
}
for kind, (text, rx) in KNOWLEDGE.items():
    case(f"knowledge_{kind}", ["plan", CUC, "--knowledge-file", "rules.yaml", "-q"], rx,
         files={"rules.yaml": text})
    if kind in ("unknown_action", "misspelt_field"):
        case(f"knowledge_validate_{kind}", ["validate", CUC, "plan.txt", "--knowledge=rules.yaml"], rx,
             files={"rules.yaml": text, "plan.txt": "(goal-cut cucumber knife cucumber_piece1)\n"})
        case(f"knowledge_export_{kind}", ["pddl", "export", CUC, "--knowledge-file", "rules.yaml", "-o", "out"],
             rx, files={"rules.yaml": text})

# ---------------------------------------------------------------- ontology overlays (through plan)
OVERLAYS = {
    "misspelt_field": ("actions:\n  - id: push\n    structure_pree: {}\n", r"mine\.yaml:3:5: actions\[0\]\.structure_pree: unknown field.*did you mean 'structure_pre'"),
    "misspelt_id": ("actions:\n  - id: put_on_topp\n    number: 23\n", r"mine\.yaml:2:9: new action 'put_on_topp'.*did you mean 'put_on_top'"),
    "duplicate_id": ("actions:\n  - id: push\n  - id: push\n", r"mine\.yaml:3:9: duplicate id 'push'"),
    "huge_number": ("actions:\n  - id: push\n    number: 100000000000000000000000\n", r"mine\.yaml:3:13: .*above the maximum 999"),
    "bad_row": ("actions:\n  - id: push\n    sec: {hand-main: N Q N}\n", r"mine\.yaml:3:\d+: actions\[0\]\.sec\.hand-main: 'N Q N' is not a row"),
    "undeclared_role": ("actions:\n  - id: punch\n    sec:\n      hand-mian: N T N\n      main-main_support: T T T\n", r"mine\.yaml:\d+:\d+: punch: .*"),
    "hand_as_role": ("actions:\n  - id: push\n    roles: {main: arg, hand: arg}\n", r"mine\.yaml"),
    "shared_number": ("actions:\n  - id: push\n    number: 1\n", r"mine\.yaml.*share number 1"),
    "actions_mapping": ("actions: {push: {}}\n", r"mine\.yaml:1:10: actions: expected a list"),
    "primitive_bad": ("actions:\n  - id: push\n    primitives: [move main]\n", r"mine\.yaml:3:18: .*movement primitive"),
}
for kind, (text, rx) in OVERLAYS.items():
    case(f"overlay_{kind}", ["plan", BOARD, "--ontology", "mine.yaml", "-q"], rx, files={"mine.yaml": text})

# ---------------------------------------------------------------- goals and flags
GOALS = {
    "syntax": ("put_on_top(cutting_board", r"--goal: cannot read"),
    "unknown_action": ("put_ontop(cutting_board, plate)", r"--goal: unknown action 'put_ontop'.*did you mean"),
    "unknown_object": ("put_on_top(board, plate)", r"--goal: unknown object 'board'"),
    "too_many_args": ("put_on_top(cutting_board, plate, table)", r"--goal: put_on_top takes 2"),
    "empty_arg": ("put_on_top(cutting_board, )", r"--goal: empty argument"),
    "same_object_twice": ("put_on_top(plate, plate)", r"--goal: 'plate' is both"),
    "support_as_main": ("push(table)", r"--goal: 'table' is a support"),
    "unknown_role": ("put_on_top(cutting_board, seconday=plate)", r"--goal: put_on_top has no argument role 'seconday'"),
    "role_twice": ("put_on_top(cutting_board, main=plate)", r"--goal: role 'main' given twice"),
    "bad_relation": ("under(plate, table)", r"--goal: "),
    "relation_arity": ("on(plate)", r"--goal: on takes 2"),
    "relation_unknown_object": ("on(cup, table)", r"--goal: unknown object 'cup'"),
    "relation_same_object": ("on(plate, plate)", r"--goal: 'on\(plate, plate\)' names the same object twice"),
    "empty_stage": ("on(plate, table);;push(plate)", r"--goal"),
}
for kind, (goal, rx) in GOALS.items():
    case(f"goal_plan_{kind}", ["plan", BOARD, "--goal", goal, "-q"], rx)
    if kind in ("syntax", "unknown_action", "unknown_object", "bad_relation", "relation_arity"):
        case(f"goal_export_{kind}", ["pddl", "export", BOARD, "--goal", goal, "-o", "out"], rx)
        case(f"goal_validate_{kind}", ["validate", BOARD, "plan.txt", "--goal", goal], rx,
             files={"plan.txt": PLAN})
        if not kind.startswith(("relation", "bad_relation")):
            case(f"goal_run_{kind}", ["run", BOARD, "--goal", goal], rx)

FLAGS = {
    "plan_max_depth_text": (["plan", BOARD, "--max-depth", "deep"], r"--max-depth: invalid int value: 'deep'"),
    "plan_search_unknown": (["plan", BOARD, "--search", "dfs"], r"--search: invalid choice: 'dfs'"),
    "plan_weight_text": (["plan", BOARD, "--weight", "heavy"], r"--weight: invalid float value"),
    "plan_unknown_flag": (["plan", BOARD, "--goals", "x"], r"unrecognized arguments: --goals"),
    "plan_no_scene": (["plan"], r"required: SCENE"),
    "affordance_main_unknown": (["affordance", BOARD, "--main", "banana"], r"banana"),
    "affordance_main_support": (["affordance", BOARD, "--main", "table"], r"--main: 'table' is a support"),
    "affordance_no_main": (["affordance", BOARD], r"required: --main"),
    "scene_show_object_unknown": (["scene", "show", BOARD, "--object", "banana"], r"banana"),
    "ontology_show_unknown": (["ontology", "show", "put_ontop"], r"unknown action 'put_ontop'.*did you mean"),
    "ontology_overlay_missing": (["ontology", "list", "--ontology", "nothing.yaml"], r"nothing\.yaml: no such file"),
    "knowledge_file_missing": (["plan", CUC, "--knowledge-file", "nothing.yaml"], r"nothing\.yaml"),
    "knowledge_file_and_switch": (["plan", CUC, "--knowledge", "--knowledge-file", "x.yaml"], r"not allowed with"),
    "knowledge_no_longer_swallows": (["validate", CUC, "--knowledge", "sas_plan"], r"sas_plan"),
    "knowledge_equals_missing": (["plan", CUC, "--knowledge=nothing.yaml"], r"nothing\.yaml"),
    "validate_plan_missing": (["validate", BOARD, "nothing.plan"], r"nothing\.plan"),
    "crosscheck_planner_unknown": (["crosscheck", BOARD, "--planners", "fast-downwards"], r"--planners: unknown planner 'fast-downwards'"),
    "crosscheck_jobs_zero": (["crosscheck", BOARD, "--jobs", "0"], r"--jobs: expected a positive number"),
    "crosscheck_nothing": (["crosscheck"], r"give SCENE files or --suite"),
    "crosscheck_scene_missing": (["crosscheck", "nothing.yaml"], r"nothing\.yaml"),
    "crosscheck_suite_missing": (["crosscheck", "--suite", "nowhere"], r"--suite: nowhere"),
    "suite_n_zero": (["suite", "generate", "--n", "0", "-o", "out"], r"--n: expected a positive number"),
    "suite_family_unknown": (["suite", "generate", "--n", "2", "--family", "towr", "-o", "out"], r"--family: unknown family 'towr'.*did you mean"),
    "suite_objects_reversed": (["suite", "generate", "--n", "2", "--objects", "9-3", "-o", "out"], r"--objects: 9 is above 3"),
    "suite_objects_text": (["suite", "generate", "--n", "2", "--objects", "many", "-o", "out"], r"--objects: expected LOW-HIGH"),
    "suite_max_objects_range": (["suite", "generate", "--n", "2", "--max-objects", "99", "-o", "out"], r"--max-objects: expected 3..16"),
    "export_no_scene": (["pddl", "export", "-o", "out"], r"SCENE: give a scene file"),
    "export_no_out": (["pddl", "export", BOARD], r"required: -o/--out"),
    "run_inject_unknown_object": (["run", BOARD, "--inject", "drop:unicorn"], r"--inject: unknown object 'unicorn'"),
    "run_inject_unknown_fault": (["run", BOARD, "--inject", "explode"], r"--inject: unknown fault 'explode'"),
    "run_backend_unknown": (["run", BOARD, "--backend", "real"], r"--backend: unknown backend 'real'; registered: "),
    "run_max_replans_text": (["run", BOARD, "--max-replans", "many"], r"--max-replans: invalid int value"),
    "directions_missing": (["geometry", "directions", "a.ply", "b.ply"], r"a\.ply: no such file"),
    "directions_radius_negative": (["geometry", "directions", "a.ply", "b.ply", "--radius", "-1"], r"--radius"),
    "directions_k_zero": (["geometry", "directions", "a.ply", "b.ply", "--k", "0"], r"--k"),
    "directions_method_unknown": (["geometry", "directions", "a.ply", "b.ply", "--method", "magic"], r"--method: invalid choice"),
    "directions_voxel_text": (["geometry", "directions", "a.ply", "b.ply", "--voxel", "big"], r"--voxel"),
    "perceive_missing": (["perceive", "nowhere"], r"nowhere: no such file or folder"),
    "perceive_empty_folder": (["perceive", "empty"], r"empty: no point clouds"),
    "synth_views_zero": (["geometry", "synth", "out", "--views", "0"], r"--views"),
    "epf_missing": (["epf", "nothing.png"], r"nothing\.png"),
    "top_unknown_command": (["plann", BOARD], r"invalid choice: 'plann'"),
}
for kind, (argv, rx) in FLAGS.items():
    files = {}
    if kind.startswith("directions_") and kind != "directions_missing":
        files = {"a.ply": ply_binary(), "b.ply": other_ply()}
    if kind == "perceive_empty_folder":
        files = {"empty/readme.txt": "no clouds here\n"}
    case(f"flag_{kind}", argv, rx, files=files)

# ---------------------------------------------------------------- plan files
PLANS = {
    "garbage": ("this is not a plan\n", r"plan\.txt:1"),
    "unknown_action": ("(fly red_apple table)\n", r"plan step 1: unknown action 'fly'"),
    "unknown_object": ("(put_on_top banana table)\n", r"plan step 1: unknown object 'banana'"),
    "too_few_args": ("(put_on_top red_apple)\n", r"plan step 1: put_on_top takes 2"),
    "binary": (bytes(range(256)), r"plan\.txt"),
    "unbalanced": ("(put_on_top red_apple table\n", r"plan\.txt:1"),
}
for kind, (text, rx) in PLANS.items():
    case(f"plan_file_{kind}", ["validate", BOARD, "plan.txt"], rx, files={"plan.txt": text})
INVALID_PLANS = {
    "no_goal_prefix": (BOARD, PLAN.replace("(goal-put_on_top", "(put_on_top"), r"lacks the 'goal-' prefix"),
    "goal_in_the_middle": (BOARD, "(goal-put_on_top red_apple table)\n" + PLAN.split("\n", 1)[1], r"invalid at step 1"),
    "wrong_piece": (CUC, "(goal-cut cucumber knife table)\n", r"goal-cut cucumber knife cucumber_piece1"),
    "missing_piece": (CUC, "(goal-cut cucumber knife)\n", r"goal-cut cucumber knife cucumber_piece1"),
    "empty": (BOARD, "; nothing\n", r"empty plan"),
    "skips_a_step": (BOARD, PLAN.split("\n", 1)[1], r"invalid at step"),
}
for kind, (scene, text, rx) in INVALID_PLANS.items():
    case(f"invalid_plan_{kind}", ["validate", scene, "plan.txt"], rx, exit=1, files={"plan.txt": text})

# ---------------------------------------------------------------- ontology lint problems (exit 1)
LINT = {
    "misspelt_field": ("actions:\n  - id: push\n    structure_pree: {main: [yes, yes, yes]}\n", r"mine\.yaml:3:5: .*unknown field 'structure_pree' \(did you mean 'structure_pre'\?\)"),
    "misspelt_role": ("actions:\n  - id: punch\n    sec:\n      hand-mian: N T N\n      main-main_support: T T T\n", r"mine\.yaml:4:7: .*'mian' \(did you mean 'main'\?\)"),
    "misspelt_overlay_id": ("actions:\n  - id: put_on_topp\n    number: 23\n", r"mine\.yaml:2:9: new action 'put_on_topp'.*did you mean 'put_on_top'"),
    "duplicate_id": ("actions:\n  - id: push\n    name: A\n  - id: push\n    name: B\n", r"mine\.yaml:4:9: duplicate id 'push'"),
    "huge_number": ("actions:\n  - id: push\n    number: 100000000000000000000000\n", r"mine\.yaml:3:13: .*above the maximum 999"),
    "bad_binding": ("actions:\n  - id: push\n    roles: {main: agr, main_support: {rests_on: main}}\n", r"mine\.yaml:3:19: .*did you mean 'arg'"),
    "bad_type": ("actions:\n  - id: push\n    type: hand\n", r"mine\.yaml:3:11: .*'hand' is not one of.*did you mean 'hand_only'"),
    "bad_row": ("actions:\n  - id: push\n    sec: {hand-main: N X N, main-main_support: T T T}\n", r"mine\.yaml:3:\d+: .*row of T, N, A"),
    "bad_marks": ("actions:\n  - id: push\n    structure_post: [yes]\n", r"mine\.yaml:3:21: .*expected 3 marks"),
    "number_text": ("actions:\n  - id: push\n    number: one\n", r"mine\.yaml:3:13: .*expected a whole number"),
    "id_uppercase": ("actions:\n  - id: Push\n", r"mine\.yaml:2:9: .*'Push' is not a name"),
    "not_a_mapping": ("- id: push\n", r"mine\.yaml:1:1: an ontology file must be a mapping"),
    "no_actions": ("nothing: here\n", r"mine\.yaml:1:1: .*(unknown field 'nothing'|missing field 'actions')"),
    "several_problems": ("actions:\n  - id: push\n    structure_pree: {}\n  - id: pull\n    typ: x\n", r"(?s)3:5: .*structure_pree.*4:9: new action 'pull'.*5:5: .*typ.*3 problem"),
}
for kind, (text, rx) in LINT.items():
    case(f"lint_{kind}", ["ontology", "lint", "mine.yaml"], rx, exit=1, files={"mine.yaml": text})

# ---------------------------------------------------------------- point clouds
binary = ply_binary()
head_len = binary.index(b"end_header\n") + len(b"end_header\n")
asc = ply_ascii()
CLOUDS = {
    "ply_truncated_binary": (binary[: head_len + (len(binary) - head_len) // 2], r"truncated"),
    "ply_header_only": (binary[:head_len], r"truncated"),
    "ply_huge_count": (binary.replace(b"vertex 60", b"vertex 1000000000"), r"1000000000 points"),
    "ply_negative_count": (binary.replace(b"vertex 60", b"vertex -5"), r"negative"),
    "ply_count_text": (binary.replace(b"vertex 60", b"vertex many"), r"not a whole number"),
    "ply_truncated_ascii": (asc[: len(asc) // 2].encode(), r"truncated"),
    "ply_garbled_row": ((asc[:asc.index("end_header")] + "end_header\n1 2\n"
                         + asc.split("end_header\n", 1)[1]).encode(), r"row 1 after the header holds 2 values"),
    "ply_not_ply": (b"this is not a ply file", r"not a PLY file"),
    "ply_no_end_header": (b"ply\nformat ascii 1.0\nelement vertex 3\n" + b"0 0 0\n" * 3, r"no complete header"),
    "ply_unknown_format": (asc.replace("format ascii", "format zip").encode(), r"unknown format"),
    "ply_no_vertex": (b"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n", r"no 'element vertex'"),
    "ply_bad_property": (asc.replace("property float x", "property quaternion x").encode(), r"cannot read 'property quaternion x'"),
    "ply_empty": (b"", r"empty"),
    "ply_nan": (ply_ascii(3).replace("0.", "nan", 1).encode() if False else
                ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
                 "0 0 0\n1 0 0\nnan 1 0\n0 0 1\n").encode(), r"NaN or inf"),
    "ply_collinear": (("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
                       "0 0 0\n1 0 0\n2 0 0\n3 0 0\n").encode(), r"one line"),
    "ply_one_point": (("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
                       "0 0 0\n").encode(), r"at least 3 distinct points"),
    "ply_binary_header": (b"ply\nformat ascii 1.0\n\xff\xfe\nend_header\n", r"not ASCII"),
    # ASCII bodies are capped by the rows the header declares before a row is read
    "ply_ascii_padded_body": (ply_ascii(3).encode() + b"0.5 0.5 0.5\n" * 10_000,
                              r"the ASCII body holds 120,\d+ bytes, more than its 3 rows can take"),
    "ply_ascii_one_long_line": (ply_ascii(1000).split("end_header\n")[0].encode() + b"end_header\n"
                                + b"1 " * 40_000 + b"\n" + b"0 0 1\n" * 999,
                                r"row 1 after the header is longer than 69,632 bytes"),
}
pcd_a = pcd()
pcd_b = pcd(data="binary")
CLOUDS_PCD = {
    "pcd_truncated_ascii": (pcd_a[: len(pcd_a) // 2], r"truncated"),
    "pcd_truncated_binary": (pcd_b[:-100], r"truncated"),
    "pcd_huge_count": (pcd_b.replace(b"POINTS 30", b"POINTS 1000000000"), r"1000000000 points"),
    "pcd_no_fields": (pcd_a.replace(b"FIELDS x y z\n", b""), r"no FIELDS line"),
    "pcd_no_xyz": (pcd_a.replace(b"FIELDS x y z", b"FIELDS a b c"), r"lack x, y or z"),
    "pcd_unknown_data": (pcd_a.replace(b"DATA ascii", b"DATA zip"), r"unknown DATA"),
    "pcd_no_data_line": (pcd_a.replace(b"DATA ascii\n", b""), r"no complete header|no DATA"),
    "pcd_compressed_truncated": (pcd_b.replace(b"DATA binary", b"DATA binary_compressed")[:-340], r"truncated|corrupt"),
    "pcd_empty": (b"", r"empty"),
    "pcd_ascii_padded_body": (pcd(3) + b"0.5 0.5 0.5\n" * 10_000, r"the ASCII body holds .* bytes, more than"),
}
for kind, (data, rx) in {**CLOUDS, **CLOUDS_PCD}.items():
    ext = ".pcd" if kind.startswith("pcd") else ".ply"
    case(f"cloud_{kind}", ["geometry", "directions", "a" + ext, "b.ply"], r"a\.(ply|pcd): .*" + rx,
         files={"a" + ext: data, "b.ply": other_ply()})
case("cloud_same_cloud_twice", ["geometry", "directions", "a.ply", "a.ply"], r"a\.ply: the same cloud as a\.ply",
     files={"a.ply": ply_binary()})
case("cloud_same_points_two_files", ["geometry", "directions", "a.ply", "b.ply"], r"b\.ply: the same cloud as a\.ply",
     files={"a.ply": ply_binary(), "b.ply": ply_binary()})
case("cloud_wrong_suffix", ["geometry", "directions", "a.xyz", "b.ply"], r"a\.xyz: unknown point cloud type",
     files={"a.xyz": "0 0 0\n", "b.ply": other_ply()})
case("cloud_npy_garbage", ["geometry", "directions", "a.npy", "b.ply"], r"a\.npy: cannot read as \.npy",
     files={"a.npy": b"\x93NUMPY garbage", "b.ply": other_ply()})
case("cloud_npy_wrong_shape", ["geometry", "directions", "a.npy", "b.ply"], r"a\.npy: expected an \(N, 3\) array",
     files={"a.npy": None, "b.ply": other_ply()})
case("cloud_perceive_truncated", ["perceive", "clouds"], r"clouds/a\.ply: truncated",
     files={"clouds/a.ply": binary[:-100], "clouds/b.ply": other_ply()})
case("cloud_npz_missing_labels", ["perceive", "scene.npz"], r"scene\.npz: missing array\(s\) labels",
     files={"scene.npz": None})


# ---------------------------------------------------------------- npy / npz headers and archives
def npy_bytes(arr: np.ndarray) -> bytes:
    import io

    buf = io.BytesIO()
    np.save(buf, arr)
    return buf.getvalue()


def npz_bytes(compressed: bool = False, **arrays) -> bytes:
    import io

    buf = io.BytesIO()
    (np.savez_compressed if compressed else np.savez)(buf, **arrays)
    return buf.getvalue()


def inflate_npy_header(data: bytes, old: bytes, new: bytes) -> bytes:
    """``data`` with the first shape ``old`` of an .npy header replaced by ``new``, that header's
    padding shortened so that its length (and the archive's member sizes) stay the same."""
    i = data.index(old)
    end = data.index(b"\n", i)
    grow = len(new) - len(old)
    assert data[end - grow:end] == b" " * grow, "not enough header padding"
    return data[:i] + new + data[i + len(old):end - grow] + data[end:]


def npz_members(members: dict[str, bytes]) -> bytes:
    """An archive of the given members, with correct sizes and CRCs (np.savez's layout)."""
    import io
    import zipfile

    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        for name, data in members.items():  # a fixed date: the file is the same every run
            zf.writestr(zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0)), data)
    return buf.getvalue()


NPZ_OK = dict(points=np.random.default_rng(0).random((30, 3)), labels=np.repeat(np.arange(3), 10))
npz_plain = npz_bytes(**NPZ_OK)
npz_packed = npz_bytes(True, **NPZ_OK)
NPZ_CASES = {
    "npz_not_a_zip": (b"this is no archive\n" * 4, r"cannot read as \.npz"),
    "npz_truncated": (npz_plain[: len(npz_plain) // 2], r"cannot read as \.npz|corrupt"),
    "npz_bad_member_header": (npz_plain.replace(b"PK\x03\x04", b"PK\x03\x05", 1), r"corrupt archive"),
    "npz_compressed_garbled": (npz_packed[:60] + bytes(40) + npz_packed[100:], r"cannot read as \.npz"),
    "npz_huge_shape": (npz_members({"points.npy": inflate_npy_header(npy_bytes(NPZ_OK["points"]),
                                                                     b"(30, 3)", b"(300000000, 3)"),
                                    "labels.npy": npy_bytes(NPZ_OK["labels"])}),
                       r"points: the header promises 7200000000 bytes"),
    "npz_bad_crc": (inflate_npy_header(npz_plain, b"(30, 3)", b"(300000000, 3)"), r"Bad CRC-32"),
    "npz_object_array": (None, r"an object array"),
    "npz_text_points": (npz_bytes(points=np.array([["a", "b", "c"]] * 5), labels=np.zeros(5, int)),
                        r"points: expected numbers"),
}
for kind, (data, rx) in NPZ_CASES.items():
    files = {"scene.npz": data if data is not None else b""}
    case(f"cloud_{kind}", ["perceive", "scene.npz"], r"scene\.npz: .*" + rx, files=files)
NPY_CASES = {
    "npy_huge_shape": (inflate_npy_header(npy_bytes(np.random.default_rng(1).random((25, 3))),
                                          b"(25, 3)", b"(999999999, 3)"), r"promises 23999999976 bytes"),
    "npy_huge_coordinates": (npy_bytes(np.random.default_rng(2).random((20, 3)) * 1e200),
                             r"out of range"),
    "npy_text": (npy_bytes(np.array([["1", "2", "3"]] * 4)), r"expected numbers"),
    "npy_version_9": (npy_bytes(np.zeros((4, 3))).replace(b"NUMPY\x01\x00", b"NUMPY\x09\x00", 1),
                      r"cannot read as \.npy|version"),
}
for kind, (data, rx) in NPY_CASES.items():
    case(f"cloud_{kind}", ["geometry", "directions", "a.npy", "b.ply"], r"a\.npy: .*" + rx,
         files={"a.npy": data, "b.ply": other_ply()})
case("out_epf_folder_under_a_file", ["epf", "frames", "-o", "input.txt/out"],
     r"input\.txt/out.*is a file",
     files={"input.txt": "x\n", "frames/a.csv": "1,2,3\n4,5,6\n7,8,9\n"})

# ---------------------------------------------------------------- overlay merging (null deletes)
MERGE = {
    "null_required_field": ("actions:\n  - id: push\n    number: null\n",
                            r"mine\.yaml:3:13: actions\[0\]\.number: expected a whole number, got nothing"),
    "null_a_needed_role": ("actions:\n  - id: put_on_top\n    roles: {secondary: null}\n",
                           r"mine\.yaml:2:9: put_on_top: args names undeclared role 'secondary'"),
    "null_row_type": ("actions:\n  - id: push\n    sec: {hand-main: 3}\n",
                      r"mine\.yaml:3:\d+: actions\[0\]\.sec\.hand-main: expected a string or null"),
    "null_in_a_list": ("actions:\n  - id: push\n    args: [main, null]\n",
                       r"mine\.yaml:3:\d+: actions\[0\]\.args\[1\]: expected a string"),
}
for kind, (text, rx) in MERGE.items():
    case(f"overlay_{kind}", ["plan", BOARD, "--ontology", "mine.yaml", "-q"], rx, files={"mine.yaml": text})
case("lint_null_required_field", ["ontology", "lint", "mine.yaml"],
     r"mine\.yaml:3:13: .*expected a whole number, got nothing", exit=1,
     files={"mine.yaml": MERGE["null_required_field"][0]})
case("lint_null_a_needed_role", ["ontology", "lint", "mine.yaml"],
     r"mine\.yaml:\d+:\d+: put_on_top: args names undeclared role 'secondary'", exit=1,
     files={"mine.yaml": MERGE["null_a_needed_role"][0]})

# ---------------------------------------------------------------- ontology diff and schema
DIFF_BROKEN = "actions:\n  - id: push\n    structure_pree: {}\n"
case("diff_missing_overlay", ["ontology", "diff", "nothing.yaml"], r"nothing\.yaml: no such file")
case("diff_broken_overlay", ["ontology", "diff", "mine.yaml"],
     r"mine\.yaml:3:5: actions\[0\]\.structure_pree: unknown field.*did you mean 'structure_pre'",
     files={"mine.yaml": DIFF_BROKEN})
case("diff_broken_base", ["ontology", "diff", "base.yaml", "ok.yaml"], r"base\.yaml:3:5",
     files={"base.yaml": DIFF_BROKEN, "ok.yaml": "actions:\n  - id: push\n    name: Shove\n"})
case("diff_three_files", ["ontology", "diff", "a.yaml", "a.yaml", "a.yaml"], r"give \[BASE\] OVERLAY",
     files={"a.yaml": "actions:\n  - id: push\n    name: Shove\n"})
case("diff_no_file", ["ontology", "diff"], r"the following arguments are required")
case("diff_binary_overlay", ["ontology", "diff", "mine.yaml"], r"mine\.yaml: .*binary",
     files={"mine.yaml": bytes(range(256))})
case("schema_unknown_kind", ["ontology", "schema", "scenes", "--print"],
     r"argument kind: invalid choice: 'scenes'")

# ---------------------------------------------------------------- --ontology only where it acts
for argv in (["scene", "show", BOARD], ["epf", "img.csv"], ["perceive", "clouds"],
             ["geometry", "directions", "a.ply", "b.ply"], ["suite", "generate", "--n", "1", "-o", "out"],
             ["ontology", "schema", "actions"]):
    name = "_".join(a for a in argv[:2] if not a.startswith(("{", "-"))).replace(".", "_")
    case(f"flag_ontology_not_on_{name}", [*argv, "--ontology", "mine.yaml"],
         r"unrecognized arguments: --ontology mine\.yaml", files={"mine.yaml": "actions: []\n"})

# ---------------------------------------------------------------- scene mappings given as lists
for fld, rx in (("kinds", r"'kinds' must map"), ("contains", r"'contains' must map"),
                ("esec", r"'esec' must be a list")):
    bad = "''" if fld == "esec" else "[]"
    case(f"scene_{fld}_empty_non_mapping", ["plan", "scene.yaml", "--goal", "on(a, table)", "-q"],
         r"scene\.yaml.*" + rx,
         files={"scene.yaml": f"objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\n{fld}: {bad}\n"})

# ---------------------------------------------------------------- shipped plans on the wrong scene
case("plan_file_shipped_on_another_scene", ["validate", CUC, f"{EX}/board_onto_plate.plan"],
     r"board_onto_plate\.plan: plan step 1: unknown object 'red_apple'")
case("invalid_plan_shipped_without_knowledge_plan", ["validate", CUC, f"{EX}/cut_cucumber.plan", "--knowledge"],
     r"invalid at step 1", exit=1)


# ================================================================ issue 24: bounded reads, strict data
# ---------------------------------------------------------------- devices instead of files
# (/dev/zero never ends, /dev/null is empty: both are refused from their stat, unopened)
DEVICE_READERS = {
    "plan_scene": (["plan", "{dev}", "-q"], r"is a device|unknown"),
    "scene_show": (["scene", "show", "{dev}"], r"is a device"),
    "scene_check": (["scene", "check", "{dev}"], r"is a device"),
    "affordance": (["affordance", "{dev}", "--main", "a"], r"is a device"),
    "export": (["pddl", "export", "{dev}", "-o", "out"], r"is a device"),
    "run": (["run", "{dev}"], r"is a device"),
    "validate_scene": (["validate", "{dev}", "plan.txt"], r"is a device"),
    "validate_plan": (["validate", BOARD, "{dev}"], r"is a device"),
    "ontology": (["plan", BOARD, "--ontology", "{dev}", "-q"], r"is a device"),
    "knowledge": (["plan", CUC, "--knowledge-file", "{dev}", "-q"], r"is a device"),
    "recipes": (["plan", BOARD, "--recipes", "{dev}", "--recipe", "x", "-q"], r"is a device"),
    "lint": (["ontology", "lint", "{dev}"], r"is a device"),
    "diff": (["ontology", "diff", "{dev}"], r"is a device"),
    "report": (["report", "{dev}"], r"is a device"),
    "epf_resume": (["epf", "frames", "-o", "out", "--resume", "{dev}", "--scheduler", "none"], r"is a device"),
    "crosscheck_resume": (["crosscheck", BOARD, "--resume", "{dev}", "--scheduler", "none"], r"is a device"),
    "directions": (["geometry", "directions", "{dev}", "b.ply"], r"unknown point cloud type"),
    "epf": (["epf", "{dev}"], r"unsupported file type"),
    # a device where a file or folder is expected: what it is, never "no such file"
    "perceive": (["perceive", "{dev}"], r"is a device, expected a point cloud file"),
    "evo_run": (["evo", "run", "{dev}", "-o", "o.txt"], r"is a device, expected a data set folder"),
    "crosscheck_scene": (["crosscheck", "{dev}", "--scheduler", "none"], r"is a device"),
    "score_truth": (["perceive", "clouds", "--truth", "{dev}"], r"--truth: is a device"),
}
for dev in ("/dev/zero", "/dev/null"):
    for kind, (argv, rx) in DEVICE_READERS.items():
        files = {"plan.txt": PLAN, "b.ply": other_ply(), "frames/a.csv": "1,2,3\n4,5,6\n7,8,9\n",
                 "clouds/a.ply": ply_binary(), "clouds/b.ply": other_ply()}
        case(f"read_{dev.rsplit('/', 1)[1]}_{kind}", [a.replace("{dev}", dev) for a in argv],
             re_escape(dev) + r".*(" + rx + ")", files=files)

# ---------------------------------------------------------------- read limits (SECPLAN_MAX_*)
LIMITED = {
    "scene": (["plan", "scene.yaml", "-q"], {"scene.yaml": SCENE}, "SECPLAN_MAX_YAML_BYTES", "100"),
    "ontology": (["plan", BOARD, "--ontology", "mine.yaml", "-q"],
                 {"mine.yaml": "actions:\n  - id: push\n    name: " + "x" * 200 + "\n"}, "SECPLAN_MAX_YAML_BYTES", "100"),
    "knowledge": (["plan", CUC, "--knowledge-file", "rules.yaml", "-q"],
                  {"rules.yaml": "rules: []\n# " + "x" * 200 + "\n"}, "SECPLAN_MAX_YAML_BYTES", "100"),
    "lint": (["ontology", "lint", "mine.yaml"],
             {"mine.yaml": "actions:\n  - id: push\n    name: " + "x" * 200 + "\n"}, "SECPLAN_MAX_YAML_BYTES", "100"),
    "plan_file": (["validate", BOARD, "plan.txt"], {"plan.txt": PLAN * 4}, "SECPLAN_MAX_TEXT_BYTES", "100"),
    "epf_csv": (["epf", "img.csv"], {"img.csv": "1,2,3\n" * 40}, "SECPLAN_MAX_TEXT_BYTES", "100"),
    "report": (["report", "r.jsonl"], {"r.jsonl": '{"task": "a", "status": "ok"}\n' * 10},
               "SECPLAN_MAX_RESULTS_BYTES", "100"),
    "report_line": (["report", "r.jsonl"], {"r.jsonl": '{"task": "' + "a" * 300 + '", "status": "ok"}\n'},
                    "SECPLAN_MAX_LINE_BYTES", "100"),
    "cloud_ply": (["geometry", "directions", "a.ply", "b.ply"], {"a.ply": ply_binary(), "b.ply": other_ply()},
                  "SECPLAN_MAX_CLOUD_POINTS", "50"),
    "cloud_npy": (["geometry", "directions", "a.npy", "b.ply"],
                  {"a.npy": npy_bytes(np.random.default_rng(3).random((80, 3))), "b.ply": other_ply()},
                  "SECPLAN_MAX_CLOUD_POINTS", "50"),
    "cloud_npz": (["perceive", "scene.npz"], {"scene.npz": npz_plain}, "SECPLAN_MAX_CLOUD_POINTS", "20"),
    "image": (["epf", "a.png"], {"a.png": png(64, 64)}, "SECPLAN_MAX_IMAGE_PIXELS", "1000"),
}
for kind, (argv, files, var, value) in LIMITED.items():
    case(f"limit_{kind}", argv, r"larger than the limit .*set " + var + " to raise it",
         files=files, env={var: value})
case("limit_option_cloud_ascii_ply", ["--limit", "points=20", "geometry", "directions", "a.ply", "b.ply"],
     r"a\.ply: 30 points is larger than the limit of 20 points", files={"a.ply": ply_ascii(), "b.ply": other_ply()})
case("limit_bad_value", ["plan", "scene.yaml", "-q"], r"SECPLAN_MAX_YAML_BYTES: expected a whole number",
     files={"scene.yaml": SCENE}, env={"SECPLAN_MAX_YAML_BYTES": "lots"})
# the same limits through the global option --limit KIND=SIZE (it wins over the variable)
LIMIT_KIND = {"SECPLAN_MAX_YAML_BYTES": "yaml", "SECPLAN_MAX_TEXT_BYTES": "text",
              "SECPLAN_MAX_RESULTS_BYTES": "results", "SECPLAN_MAX_LINE_BYTES": "line",
              "SECPLAN_MAX_CLOUD_POINTS": "points", "SECPLAN_MAX_IMAGE_PIXELS": "pixels"}
for kind, (argv, files, var, value) in LIMITED.items():
    k = LIMIT_KIND[var]
    case(f"limit_option_{kind}", ["--limit", f"{k}={value}"] + argv,
         r"larger than the limit .*set " + var + r" to raise it, or pass --limit "
         + {"points": "cloud", "pixels": "image"}.get(k, k) + "=SIZE", files=files)
case("limit_option_over_variable", ["--limit", "yaml=100", "plan", "scene.yaml", "-q"],
     r"scene.yaml: .*larger than the limit of 100 bytes", files={"scene.yaml": SCENE},
     env={"SECPLAN_MAX_YAML_BYTES": "1G"})
case("limit_option_twice_last_wins", ["--limit", "yaml=1M", "--limit", "yaml=100", "plan",
                                      "scene.yaml", "-q"],
     r"larger than the limit of 100 bytes", files={"scene.yaml": SCENE})
for name, value, rx in (("unknown_kind", "bytes=1M", r"expected KIND=SIZE with KIND one of yaml"),
                        ("no_size", "yaml", r"expected KIND=SIZE"),
                        ("bad_size", "yaml=lots", r"yaml: expected a whole number"),
                        ("zero", "yaml=0", r"yaml: must be positive"),
                        ("negative", "pixels=-5", r"image: must be positive")):
    case(f"limit_option_{name}", ["--limit", value, "plan", "scene.yaml", "-q"],
         r"argument --limit: " + rx, files={"scene.yaml": SCENE})

# ---------------------------------------------------------------- images: size from the header
IMAGES = {
    "png_huge_header": ("a.png", png_header(20000, 20000) + bytes(64), r"20000x20000 = 400,000,000 pixels"),
    "png_huge_width": ("a.png", png_header(2**31 - 1, 1) + bytes(64), r"pixels is larger than the limit"),
    "png_zero_size": ("a.png", png_header(0, 10) + bytes(64), r"header says 0x10 pixels"),
    "png_no_ihdr": ("a.png", b"\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDX" + bytes(40), r"without its IHDR"),
    "png_truncated": ("a.png", png(32, 32)[:60], r"cannot decode this file as an image"),
    "jpeg_huge_header": ("a.jpg", jpeg_header(30000, 30000), r"30000x30000 = 900,000,000 pixels"),
    "jpeg_garbled_markers": ("a.jpg", b"\xff\xd8\x00\x10garbage" + bytes(40), r"markers are corrupt"),
    "jpeg_no_frame": ("a.jpg", b"\xff\xd8\xff\xe0\x00\x04ab" * 3, r"without a frame header"),
    "bmp_huge_header": ("a.bmp", b"BM" + bytes(16) + struct.pack("<ii", 40000, -40000) + bytes(40),
                        r"40000x40000"),
    "not_an_image": ("a.png", b"just some text, not a picture\n" * 4, r"cannot decode this file as an image"),
}
for kind, (name, data, rx) in IMAGES.items():
    case(f"image_epf_{kind}", ["epf", name], re_escape(name) + r": .*" + rx, files={name: data})
for kind in ("png_huge_header", "jpeg_huge_header", "not_an_image"):
    name, data, rx = IMAGES[kind]
    case(f"image_epf_folder_{kind}", ["epf", "frames", "-o", "out", "--scheduler", "none"],
         r"frames/" + re_escape(name) + r": .*" + rx, files={f"frames/{name}": data})

# ---------------------------------------------------------------- results files that are not text
RESULTS_BAD = {
    "binary": (b"\x89PNG\r\n\x1a\n" + bytes(range(256)), r"r\.jsonl:1: not UTF-8 text"),
    "nul_bytes": (b'{"task": "a", "status": "ok"}\n\x00\x00\x00\n', r"r\.jsonl:2: a binary file"),
    "latin1": ('{"task": "caf\xe9", "status": "ok"}\n'.encode("latin-1"), r"r\.jsonl:1: not UTF-8"),
    "not_json": (b"hello\n", r"r\.jsonl:1: not a JSON line"),
    "folder": (None, r"r\.jsonl: is a folder"),
}
for kind, (data, rx) in RESULTS_BAD.items():
    files = {"r.jsonl/keep.txt": "x"} if data is None else {"r.jsonl": data}
    case(f"results_report_{kind}", ["report", "r.jsonl"], rx, files=files)
    case(f"results_epf_resume_{kind}", ["epf", "frames", "-o", "out", "--resume", "r.jsonl",
                                        "--scheduler", "none"], r"--resume: .*" + rx,
         files={**files, "frames/a.csv": "1,2,3\n4,5,6\n7,8,9\n"})
    case(f"results_crosscheck_resume_{kind}", ["crosscheck", BOARD, "--resume", "r.jsonl",
                                               "--scheduler", "none"], r"--resume: .*" + rx, files=files)

# ---------------------------------------------------------------- strict scenes, every command
STRICT_BASE = ("objects: [table, bottle, jar, a]\nsupports: [table]\n"
               "relations: ['bottle on table', 'jar on table', 'a on table']\n")
STRICT_SCENES = {
    "two_holders": (STRICT_BASE + "contains: {bottle: sauce, jar: sauce}\n",
                    r"contains\.jar: 'sauce' is contained in 'bottle' and in 'jar'"),
    "contained_twice": (STRICT_BASE + "contains: {bottle: [sauce, sauce]}\n", r"'sauce' is contained twice"),
    "duplicate_relations": (STRICT_BASE + "relations: ['a on table']\n",
                            r":4:1: invalid YAML: duplicate key 'relations' \(first at line 3\)"),
    "duplicate_holder": (STRICT_BASE + "contains:\n  bottle: sauce\n  bottle: oil\n",
                         r":6:3: invalid YAML: duplicate key 'bottle' \(first at line 5\)"),
    "duplicate_position": (STRICT_BASE + "positions:\n  a: [0, 0, 0]\n  a: [1, 1, 1]\n",
                           r":6:3: invalid YAML: duplicate key 'a'"),
    "name_newline": ("objects: [table, \"a\\n\"]\nsupports: [table]\nrelations: ['a on table']\n",
                     r"objects: invalid object name 'a\\n'"),
    "name_trailing_space": ("objects: [table, \"a \"]\nsupports: [table]\n", r"invalid object name 'a '"),
    "name_control": ("objects: [table, \"a\\x01\"]\nsupports: [table]\n", r"invalid object name"),
    "support_newline": ("objects: [table, a]\nsupports: [\"table\\n\"]\nrelations: ['a on table']\n",
                        r"supports\[0\]: invalid object name"),
    "nan_position": (STRICT_BASE + "positions: {a: [.nan, 0, 0]}\n", r"positions\.a: .*NaN or infinity"),
    "inf_position": (STRICT_BASE + "positions: {a: [0, .inf, 0]}\n", r"positions\.a: .*NaN or infinity"),
    "overflow_position": (STRICT_BASE + "positions: {a: [0, 0, 1.0e+999]}\n", r"NaN or infinity"),
    "nan_size": (STRICT_BASE + "sizes: {a: [.NaN, 1, 1]}\n", r"sizes\.a: .*NaN or infinity"),
    "negative_size": (STRICT_BASE + "sizes: {a: [0.1, -0.2, 0.1]}\n", r"sizes\.a: .*never negative"),
    "zero_size": (STRICT_BASE + "sizes: {a: [0, 0, 0]}\n", r"sizes\.a: .*not zero along every axis"),
}


def scene_rx(rx: str) -> str:
    """The message of a scene case: the file, then ``rx`` (which may start at ``:line:col``)."""
    return r"scene\.yaml" + (rx if rx.startswith(":") else r":.*" + rx)


STRICT_COMMANDS = {
    "plan": ["plan", "scene.yaml", "--goal", "on(a, jar)", "-q"],
    "check": ["scene", "check", "scene.yaml"],
    "show": ["scene", "show", "scene.yaml"],
    "affordance": ["affordance", "scene.yaml", "--main", "a"],
    "export": ["pddl", "export", "scene.yaml", "--goal", "on(a, jar)", "-o", "out"],
    # checked before any task runs: exit 2 and the line, not a task error (exit 1)
    "crosscheck": ["crosscheck", "scene.yaml", "--goal", "on(a, jar)", "--scheduler", "none",
                   "--planners", "none"],
}
for kind, (text, rx) in STRICT_SCENES.items():
    for cmd, argv in STRICT_COMMANDS.items():
        case(f"strict_scene_{cmd}_{kind}", argv, scene_rx(rx), files={"scene.yaml": text})
for kind in ("two_holders", "duplicate_relations", "nan_position", "negative_size", "name_newline"):
    text, rx = STRICT_SCENES[kind]
    case(f"strict_scene_run_{kind}", ["run", "scene.yaml", "--goal", "on(a, jar)"], scene_rx(rx),
         files={"scene.yaml": text})
    case(f"strict_scene_validate_{kind}", ["validate", "scene.yaml", "plan.txt", "--goal", "on(a, jar)"],
         scene_rx(rx), files={"scene.yaml": text, "plan.txt": "(put_on_top a jar)\n"})
    case(f"strict_scene_pddl_export_domain_{kind}", ["pddl", "export", "scene.yaml", "-o", "out",
                                                    "--goal", "on(a, jar)", "--force"], scene_rx(rx),
         files={"scene.yaml": text})

# ---------------------------------------------------------------- strict overlays, lint and loaders
STRICT_OVERLAYS = {
    "version_2": ("version: 2\nactions: []\n", r"mine\.yaml:1:10: version: 2 is not supported"),
    "version_text": ("version: one\nactions: []\n", r"mine\.yaml:1:10: version: 'one' is not supported"),
    "alias_is_an_id": ("actions:\n  - id: put_on_top\n    aliases: [take_down]\n",
                       r"alias 'take_down' is already the id of 'take_down'"),
    "alias_of_another": ("actions:\n  - id: take_down\n    aliases: [pick_and_place]\n",
                         r"alias 'pick_and_place' is already the (name|alias) of 'put_on_top'"),
    "alias_is_a_relation": ("actions:\n  - id: take_down\n    aliases: [beside]\n",
                            r"alias 'beside' is a relation name"),
    "id_newline": ("actions:\n  - id: \"push\\n\"\n", r"mine\.yaml:2:9: .*'push\\n' is not a name"),
    "role_newline": ("actions:\n  - id: push\n    args: [\"main\\n\"]\n", r"mine\.yaml:3:\d+: .*is not a name"),
    "self_binding": ("actions:\n  - id: take_down\n    roles:\n      primary: {rests_on: primary}\n",
                     r"role 'primary' is bound as \{rests_on: primary\}, to its own object"),
}
for kind, (text, rx) in STRICT_OVERLAYS.items():
    case(f"strict_overlay_plan_{kind}", ["plan", BOARD, "--ontology", "mine.yaml", "-q"], rx,
         files={"mine.yaml": text})
    case(f"strict_overlay_lint_{kind}", ["ontology", "lint", "mine.yaml"], rx, exit=1,
         files={"mine.yaml": text})
    case(f"strict_overlay_export_{kind}", ["pddl", "export", BOARD, "--ontology", "mine.yaml", "-o", "out"],
         rx, files={"mine.yaml": text})
    case(f"strict_overlay_affordance_{kind}", ["affordance", BOARD, "--main", "red_apple", "--ontology",
                                               "mine.yaml"], rx, files={"mine.yaml": text})
ID_IS_RELATION = ("actions:\n  - id: \"on\"\n    number: 990\n    name: On relation\n    type: hand_only\n"
                  "    args: [main]\n    roles: {main: arg}\n    sec: {hand-main: N T N}\n"
                  "    structure_pre: {main: [yes, yes, yes]}\n    structure_post: [yes, yes, yes]\n"
                  "    changes_structure: false\n")
case("strict_overlay_plan_id_is_a_relation", ["plan", BOARD, "--ontology", "mine.yaml", "-q"],
     r"mine\.yaml:2:9: on: the id is a relation name", files={"mine.yaml": ID_IS_RELATION})
case("strict_overlay_lint_id_is_a_relation", ["ontology", "lint", "mine.yaml"],
     r"mine\.yaml:2:\d+: on: the id is a relation name", exit=1, files={"mine.yaml": ID_IS_RELATION})
DUP_KEYS = {
    "ontology_roles": ("mine.yaml", "actions:\n  - id: put_on_top\n    roles: {main: arg, main: arg}\n",
                       r"mine\.yaml:3:\d+: invalid YAML: duplicate key 'main' \(first at line 3, column \d+\)"),
    "ontology_field": ("mine.yaml", "actions:\n  - id: push\n    name: A\n    name: B\n",
                       r"mine\.yaml:4:5: invalid YAML: duplicate key 'name' \(first at line 3\)"),
    "ontology_top": ("mine.yaml", "actions: []\nactions: []\n", r"mine\.yaml:2:1: invalid YAML: duplicate key 'actions'"),
    "ontology_sec_row": ("mine.yaml", "actions:\n  - id: push\n    sec:\n      hand-main: N T N\n      hand-main: N N N\n",
                         r"mine\.yaml:5:7: invalid YAML: duplicate key 'hand-main'"),
}
for kind, (name, text, rx) in DUP_KEYS.items():
    case(f"dupkey_plan_{kind}", ["plan", BOARD, "--ontology", name, "-q"], rx, files={name: text})
    case(f"dupkey_lint_{kind}", ["ontology", "lint", name], rx, files={name: text})
    case(f"dupkey_diff_{kind}", ["ontology", "diff", name], rx, files={name: text})

# ---------------------------------------------------------------- strict knowledge and recipes
STRICT_KNOWLEDGE = {
    "duplicate_rule_id": ("rules:\n  - {id: r, actions: [cut], kind: knife}\n  - {id: r, actions: [cut], kind: knife}\n",
                          r"rules\.yaml:3:10: rules\[1\]\.id: duplicate rule id 'r' \(first at rules\.yaml:2:10\)"),
    "rule_id_newline": ("rules:\n  - {id: \"r\\n\", actions: [cut], kind: knife}\n", r"invalid rule id 'r\\n'"),
    "rule_id_space": ("rules:\n  - {id: \"my rule\", actions: [cut], kind: knife}\n", r"invalid rule id 'my rule'"),
    "action_newline": ("rules:\n  - {id: r, actions: [\"cut\\n\"], kind: knife}\n",
                       r"actions\[0\]: 'cut\\n' has leading or trailing space"),
    "version_2": ("version: 2\nrules: []\n", r"rules\.yaml:1:10: version: 2 is not supported"),
    "duplicate_field": ("rules:\n  - id: r\n    actions: [cut]\n    kind: knife\n    kind: fork\n",
                        r"rules\.yaml:5:5: invalid YAML: duplicate key 'kind'"),
    "duplicate_rules_key": ("rules: []\nrules: []\n", r"rules\.yaml:2:1: invalid YAML: duplicate key 'rules'"),
}
for kind, (text, rx) in STRICT_KNOWLEDGE.items():
    case(f"strict_knowledge_plan_{kind}", ["plan", CUC, "--knowledge-file", "rules.yaml", "-q"], rx,
         files={"rules.yaml": text})
    case(f"strict_knowledge_validate_{kind}", ["validate", CUC, "plan.txt", "--knowledge-file", "rules.yaml"],
         rx, files={"rules.yaml": text, "plan.txt": "(goal-cut cucumber knife cucumber_piece1)\n"})
    case(f"strict_knowledge_export_{kind}", ["pddl", "export", CUC, "--knowledge-file", "rules.yaml", "-o", "out"],
         rx, files={"rules.yaml": text})


def doubling_recipes(levels: int) -> str:
    """Recipes r0..r<levels>, each calling the one below twice: 2^levels target actions."""
    lines = ["recipes:", "  r0:", "    steps:", "      - put_on_top(red_apple, table)"]
    for i in range(1, levels + 1):
        lines += [f"  r{i}:", "    steps:", f"      - r{i - 1}", f"      - r{i - 1}"]
    return "\n".join(lines) + "\n"


RECIPES_BAD = {
    "exponential": (doubling_recipes(60), "r60", r"r60 expands to 1,152,921,504,606,846,976 target actions"),
    "just_too_long": (doubling_recipes(10), "r10", r"r10 expands to 1,024 target actions, more than 1,000"),
    "version_2": ("version: 2\nrecipes: {}\n", "x", r"recipes\.yaml:1:10: version: 2 is not supported"),
    "duplicate_recipe": ("recipes:\n  a:\n    steps: [push(red_apple)]\n  a:\n    steps: [push(red_apple)]\n",
                         "a", r"recipes\.yaml:4:3: invalid YAML: duplicate key 'a'"),
}
for kind, (text, name, rx) in RECIPES_BAD.items():
    case(f"recipes_plan_{kind}", ["plan", BOARD, "--recipes", "recipes.yaml", "--recipe", name, "-q"], rx,
         files={"recipes.yaml": text})
    case(f"recipes_plan_json_{kind}", ["plan", BOARD, "--recipes", "recipes.yaml", "--recipe", name,
                                       "--json"], rx, files={"recipes.yaml": text})
case("goal_plan_too_many_stages", ["plan", BOARD, "--goal", "; ".join(["on(red_apple, table)"] * 1001), "-q"],
     r"--goal: 1,001 stages, more than 1,000")
case("goal_scene_too_many_stages", ["plan", "scene.yaml", "-q"], r"goal: 1,001 stages, more than 1,000",
     files={"scene.yaml": SCENE.replace("goal: put_on_top(cutting_board, plate)\n", "")
            + "goal: [" + ", ".join(["'on(red_apple, table)'"] * 1001) + "]\n"})

# ---------------------------------------------------------------- impossible requests
case("affordance_main_is_secondary", ["affordance", BOARD, "--main", "red_apple", "--secondary", "red_apple"],
     r"--secondary: 'red_apple' is also main")
case("affordance_main_is_primary", ["affordance", BOARD, "--main", "red_apple", "--primary", "red_apple"],
     r"--primary: 'red_apple' is also main")
case("affordance_primary_is_secondary", ["affordance", f"{EX}/push_apple_to_pedestal.yaml", "--main",
                                         "green_apple", "--primary", "pedestal", "--secondary", "pedestal"],
     r"--secondary: 'pedestal' is also primary")
for fault in ("drop", "push", "unreachable"):
    case(f"run_inject_{fault}_a_support", ["run", BOARD, "--inject", f"{fault}:table"],
         rf"--inject: {fault}:table: 'table' is a support")


def write_all() -> int:
    """Re-create ``cases/`` from :data:`ALL`; return the number of cases."""
    import io

    if CASES.exists():
        shutil.rmtree(CASES)
    for name, spec in ALL:
        d = CASES / name
        d.mkdir(parents=True)
        for rel, data in spec["files"].items():
            p = d / rel
            p.parent.mkdir(parents=True, exist_ok=True)
            if data == b"" and name == "cloud_npz_object_array":  # an object array, saved
                buf = io.BytesIO()  # with pickles allowed (secplan must not load it)
                np.savez(buf, points=np.array([object(), 1], dtype=object), labels=np.zeros(2))
                data = buf.getvalue()
            if data is None:  # numpy files, made here
                buf = io.BytesIO()
                if rel.endswith(".npy"):
                    np.save(buf, np.zeros((4, 2)))
                else:
                    np.savez(buf, points=np.random.default_rng(0).random((10, 3)))
                data = buf.getvalue()
            if isinstance(data, str):
                p.write_text(data, encoding="utf-8")
            else:
                p.write_bytes(data)
        doc = {"argv": spec["argv"], "exit": spec["exit"], "message": spec["message"]}
        if spec["env"]:
            doc["env"] = spec["env"]
        (d / "case.yaml").write_text(yaml.safe_dump(doc, sort_keys=False, width=1000), encoding="utf-8")
    names = [n for n, _ in ALL]
    assert len(names) == len(set(names)), "duplicate case names"
    return len(ALL)


if __name__ == "__main__":
    print(f"wrote {write_all()} cases to {CASES}")
