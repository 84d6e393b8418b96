"""Reliability targets of issue 24: every refusal < 2 s, peak memory of any rejected
oversized input < 200 MB, a 5 MiB scene loaded in < 2 s.

Three tables, each measured here:

* **refusals by class**: one awkward input per class (a device, a FIFO, a 6 MiB YAML, an
  alias bomb, deep nesting, a PNG/JPEG header promising 4-9 * 10^8 pixels, PLY/NPY headers
  promising 10^9 points, ASCII PLY bodies of 3 GiB (sparse) under 3 and 10^9 declared
  points, a binary results file, an exponential recipe, duplicate keys, NaN positions, an
  overlay alias clash, a scheduler nobody listens on, ``perceive /dev/zero``, a limit
  lowered by ``--limit``), each run as a fresh
  ``secplan`` process: wall time (process start included) and peak RSS (``wait4``), beside
  the same figures for ``secplan scene check`` on a small valid scene (the floor every
  command pays: interpreter and imports);
* **the corpus**: every case of ``tests/bad_input/cases`` run by the corpus runner (one
  bounded process, in-process calls: no start-up), the slowest case of each group;
* **scene load time by size**: ``load_scene`` (in process, median of ``--runs``) on scenes
  of 0.5, 1, 2 and 5 MiB of two shapes - ``relations`` (a block list of relation strings:
  about 18 bytes per YAML node) and ``esec`` (flow mappings of free directions: about 5
  bytes per node, the densest a scene gets) - beside the same load with the event reader
  switched off (the node path it replaced: the "before" column, in the same run) - and
  ``secplan scene check`` on the 5 MiB ones.

    .venv/bin/python benchmarks/reliability.py            # writes the reliability section
    .venv/bin/python benchmarks/reliability.py --quick    # seconds: few classes, small sizes, nothing written
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _report import command_line, machine_line, write_results, write_section  # noqa: E402

REFUSAL_S = 2.0
PEAK_MB = 200.0
LOAD_S = 2.0
MiB = 1024 * 1024
BOARD = str(ROOT / "examples" / "board_onto_plate.yaml")
SMALL = ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\n")


def secplan() -> list[str]:
    script = Path(sys.executable).parent / "secplan"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "secplan"]


#: a small process that starts the command and reports what ``wait4`` says of it. Linux
#: carries a process's peak RSS across ``fork`` and ``exec`` (the child's ``ru_maxrss`` is
#: at least its parent's peak when it was started), so a command started by this
#: benchmark - hundreds of MB after the load table - reported the benchmark's own peak;
#: started by this launcher it reports its own, or the launcher's (about 15 MB: a bare
#: ``python -c pass`` measures that) where that is larger
_LAUNCHER = """
import json, os, subprocess, sys, time
t0 = time.perf_counter()
p = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
err = p.stderr.read().decode("utf-8", "replace")
_, status, usage = os.wait4(p.pid, 0)
print(json.dumps({"exit": os.waitstatus_to_exitcode(status), "seconds": time.perf_counter() - t0,
                  "peak_mb": usage.ru_maxrss / 1024, "stderr": err.strip().splitlines()}))
"""


def measured(argv: list[str], cwd: Path, env: dict[str, str] | None = None) -> dict:
    """Run ``argv`` as a fresh process: exit code, wall seconds, peak RSS (MB), stderr lines
    (through :data:`_LAUNCHER`, so the peak is the command's own)."""
    full_env = {**os.environ, **(env or {})}
    out = subprocess.run([sys.executable, "-S", "-c", _LAUNCHER, *argv], cwd=cwd, env=full_env,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


# --- inputs ---------------------------------------------------------------------------------


def png_header(width: int, height: int) -> bytes:
    chunk = b"IHDR" + struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + chunk + struct.pack(">I", zlib.crc32(chunk))


def jpeg_header(width: int, height: int) -> bytes:
    app0 = b"\xff\xe0" + struct.pack(">H", 16) + b"JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00"
    return b"\xff\xd8" + app0 + b"\xff\xc0" + struct.pack(">HBHHB", 11, 8, height, width, 1) + b"\x01\x11\x00"


def relations_scene(size: int) -> str:
    """A scene of about ``size`` bytes: 120 objects and a long block list of relations."""
    n = 120
    head = ("objects: [table, " + ", ".join(f"obj{i}" for i in range(1, n)) + "]\n"
            "supports: [table]\nrelations:\n")
    out, got, k = [head], len(head), 0
    while got < size - 40:
        line = f"  - obj{k % (n - 1) + 1} on table\n"
        out.append(line)
        got += len(line)
        k += 1
    return "".join(out)


def esec_scene(size: int) -> str:
    """A scene of about ``size`` bytes whose bulk is perception's free-direction entries."""
    n = 120
    head = ("objects: [table, " + ", ".join(f"obj{i}" for i in range(1, n)) + "]\n"
            "supports: [table]\nrelations: [" + ", ".join(f"'obj{i} on table'" for i in range(1, n))
            + "]\nesec:\n")
    out, got, k = [head], len(head), 0
    while got < size - 120:
        line = (f"  - {{a: obj{k % (n - 1) + 1}, b: table, relation: on, blocked: [-z], "
                "free: [+x, -x, +y, -y, +z]}\n")
        out.append(line)
        got += len(line)
        k += 1
    return "".join(out)


def ply_header(points: int) -> bytes:
    return (f"ply\nformat binary_little_endian 1.0\nelement vertex {points}\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n").encode() + bytes(1200)


def npy_header(rows: int) -> bytes:
    import io

    import numpy as np

    buf = io.BytesIO()
    np.save(buf, np.zeros((25, 3)))
    data = buf.getvalue()
    return data.replace(b"(25, 3)", f"({rows}, 3)".encode()).replace(b" " * (len(str(rows)) - 2) + b"\n", b"\n", 1)


def refusal_inputs(work: Path, quick: bool) -> list[tuple[str, list[str], dict[str, str]]]:
    """``(class, argv, env)`` of every refusal measured, their files written under ``work``."""
    sp = secplan()
    (work / "small.yaml").write_text(SMALL)
    (work / "huge.yaml").write_text(relations_scene(6 * MiB))
    bomb = ["objects: [table, a]", "supports: [table]", "relations: ['a on table']", "notes:",
            "  l0: &a0 [x, x, x, x, x, x, x, x, x]"]
    bomb += [f"  l{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 12)]
    (work / "bomb.yaml").write_text("\n".join(bomb) + "\n")
    (work / "deep.yaml").write_text("a: " + "[" * 20000 + "]" * 20000 + "\n")
    (work / "big.png").write_bytes(png_header(20000, 20000) + bytes(64))
    (work / "big.jpg").write_bytes(jpeg_header(30000, 30000))
    (work / "big.ply").write_bytes(ply_header(10**9))
    (work / "big.npy").write_bytes(npy_header(10**9))
    (work / "b.ply").write_bytes(ply_header(3)[:-1200] + bytes(36))
    for name, count in (("padded.ply", 3), ("count.ply", 10**9)):  # 3 GiB bodies, sparse
        with open(work / name, "wb") as fh:
            fh.write(f"ply\nformat ascii 1.0\nelement vertex {count}\nproperty float x\n"
                     "property float y\nproperty float z\nend_header\n".encode())
            fh.truncate(3 << 30)
    (work / "bin.jsonl").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 64)
    rec = ["recipes:", "  r0:", "    steps:", "      - put_on_top(red_apple, table)"]
    for i in range(1, 61):
        rec += [f"  r{i}:", "    steps:", f"      - r{i - 1}", f"      - r{i - 1}"]
    (work / "recipes.yaml").write_text("\n".join(rec) + "\n")
    (work / "dup.yaml").write_text(SMALL + "relations: ['a on table']\n")
    (work / "nan.yaml").write_text(SMALL + "positions: {a: [.nan, 0, 0]}\n")
    (work / "alias.yaml").write_text("actions:\n  - id: put_on_top\n    aliases: [take_down]\n")
    (work / "frames").mkdir(exist_ok=True)
    (work / "frames" / "a.csv").write_text("1,2,3\n4,5,6\n7,8,9\n")
    fifo = work / "pipe.yaml"
    if not fifo.exists():
        os.mkfifo(fifo)
    out = [
        ("baseline: valid small scene (scene check)", sp + ["scene", "check", "small.yaml"], {}),
        ("device: plan /dev/zero", sp + ["plan", "/dev/zero"], {}),
        ("FIFO as a scene", sp + ["plan", "pipe.yaml"], {}),
        ("6 MiB scene YAML", sp + ["plan", "huge.yaml"], {}),
        ("alias bomb (9^12 nodes)", sp + ["plan", "bomb.yaml"], {}),
        ("PNG header 20000x20000", sp + ["epf", "big.png"], {}),
        ("PLY header 10^9 points", sp + ["geometry", "directions", "big.ply", "b.ply"], {}),
        ("exponential recipe (2^60)", sp + ["plan", BOARD, "--recipes", "recipes.yaml", "--recipe", "r60"], {}),
        ("duplicate YAML key", sp + ["plan", "dup.yaml"], {}),
    ]
    if not quick:
        out += [
            ("nesting 20000 deep", sp + ["plan", "deep.yaml"], {}),
            ("JPEG header 30000x30000", sp + ["epf", "big.jpg"], {}),
            (".npy header 10^9 rows", sp + ["geometry", "directions", "big.npy", "b.ply"], {}),
            ("ASCII PLY: 3 points, 3 GiB body", sp + ["geometry", "directions", "padded.ply", "b.ply"], {}),
            ("ASCII PLY: 10^9 points, 3 GiB body", sp + ["geometry", "directions", "count.ply", "b.ply"], {}),
            ("perceive /dev/zero", sp + ["perceive", "/dev/zero"], {}),
            ("--limit yaml=1K, a 6 MiB scene", sp + ["--limit", "yaml=1K", "plan", "huge.yaml"], {}),
            ("binary --resume file", sp + ["epf", "frames", "-o", "out", "--resume", "bin.jsonl",
                                           "--scheduler", "none"], {}),
            ("binary results file (report)", sp + ["report", "bin.jsonl"], {}),
            ("NaN position", sp + ["scene", "check", "nan.yaml"], {}),
            ("overlay alias clash", sp + ["plan", BOARD, "--ontology", "alias.yaml"], {}),
            ("run --inject drop:table", sp + ["run", BOARD, "--inject", "drop:table"], {}),
            ("--scheduler tcp://127.0.0.1:1", sp + ["epf", "frames", "-o", "out2", "--scheduler",
                                                    "tcp://127.0.0.1:1"], {}),
        ]
    return out


def refusals(quick: bool) -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for label, argv, env in refusal_inputs(work, quick):
            r = measured(argv, work, env)
            rows.append({"class": label, **r})
            print(f"  {label:<40} exit {r['exit']}  {r['seconds']:.2f} s  {r['peak_mb']:.0f} MB  "
                  f"{(r['stderr'] or [''])[-1][:90]}", flush=True)
    return rows


def group_of(name: str) -> str:
    """A corpus case's group: its first word (``cloud``, ``flag``), or two for the families
    that the docs table lists apart (``strict_scene``, ``read_zero``, ``yaml_ontology``)."""
    two = ("strict_", "read_", "results_", "yaml_", "out_", "image_")
    return "_".join(name.split("_")[:2]) if name.startswith(two) else name.split("_")[0]


def corpus(quick: bool) -> dict[str, dict]:
    """Slowest case of each corpus group (:func:`group_of`), from the runner."""
    cases = ROOT / "tests" / "bad_input" / "cases"
    names = sorted(p.name for p in cases.iterdir() if (p / "case.yaml").is_file())
    if quick:
        seen: set[str] = set()
        names = [n for n in names if not (g := group_of(n)) in seen and not seen.add(g)][:12]
    with tempfile.TemporaryDirectory() as tmp:
        import shutil

        copy = Path(tmp) / "cases"
        shutil.copytree(cases, copy)
        out = Path(tmp) / "r.jsonl"
        subprocess.run([sys.executable, str(ROOT / "tests" / "bad_input" / "runner.py"), str(copy),
                        str(out), *names], check=True, timeout=60 + 6 * len(names))
        results = [json.loads(line) for line in out.read_text().splitlines()]
    groups: dict[str, dict] = {}
    for r in results:
        g = group_of(r["name"])
        e = groups.setdefault(g, {"cases": 0, "max_s": 0.0, "slowest": ""})
        e["cases"] += 1
        if r["seconds"] > e["max_s"]:
            e["max_s"], e["slowest"] = r["seconds"], r["name"]
    return groups


def _median_load(path: Path, runs: int) -> float:
    from secplan.sec.scene import load_scene

    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        load_scene(path)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _node_path_load(path: Path, runs: int) -> float:
    """:func:`_median_load` with the event reader switched off: every document composed
    into nodes with marks, as before it (the "before" column, measured in the same run)."""
    from secplan.sec import yamlevents

    def declined(*_a, **_k):
        raise yamlevents.Declined

    saved = yamlevents.build
    yamlevents.build = declined
    try:
        return _median_load(path, runs)
    finally:
        yamlevents.build = saved


def _events_only(path: Path, runs: int) -> float:
    """Median seconds for libyaml's event stream of ``path`` alone, through PyYAML, building
    nothing: the floor of the event reader (what it adds is the rest of ``load_scene``)."""
    import yaml

    text = path.read_text(encoding="utf-8")
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        get = yaml._yaml.CParser(text).get_event
        while get() is not None:
            pass
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def loads(quick: bool, runs: int) -> list[dict]:
    rows = []
    sizes = (0.5, 1) if quick else (0.5, 1, 2, 5)
    with tempfile.TemporaryDirectory() as tmp:
        for shape, make in (("relations", relations_scene), ("esec", esec_scene)):
            for mib in sizes:
                path = Path(tmp) / f"{shape}_{mib}.yaml"
                path.write_text(make(int(mib * MiB)))
                row = {"shape": shape, "mib": mib, "bytes": path.stat().st_size,
                       "median_s": _median_load(path, runs),
                       "node_path_s": _node_path_load(path, runs),
                       "events_only_s": _events_only(path, runs)}
                if mib == max(sizes):
                    row["cli"] = measured(secplan() + ["scene", "check", str(path)], Path(tmp))
                rows.append(row)
                print(f"  {shape:<9} {mib:>4} MiB  load_scene {row['median_s']:.2f} s "
                      f"(node path {row['node_path_s']:.2f} s, events alone "
                      f"{row['events_only_s']:.2f} s)"
                      + (f"  secplan scene check {row['cli']['seconds']:.2f} s "
                         f"{row['cli']['peak_mb']:.0f} MB" if "cli" in row else ""), flush=True)
    return rows


def report(ref: list[dict], groups: dict[str, dict], load: list[dict], runs: int,
           loadavg: tuple[float, float]) -> str:
    base = ref[0]
    lines = [machine_line(), "", f"Command: `{command_line()}`. The machine was shared with other "
             f"work (2 cores; 1-minute load average {loadavg[0]:.1f} at the start, "
             f"{loadavg[1]:.1f} at the end): wall times are upper bounds of a quiet machine's.", "",
             f"### Refusals by class (target: < {REFUSAL_S:g} s each, peak < {PEAK_MB:g} MB)", "",
             "One fresh `secplan` process per row; wall time includes the process start and "
             "imports, which the first row (a valid small scene, exit 0) shows alone.", "",
             "| class | exit | wall s | peak RSS MB | above the first row MB | message |",
             "|---|---:|---:|---:|---:|---|"]
    for r in ref:
        msg = (r["stderr"] or [""])[-1].replace("|", "\\|")
        msg = msg if len(msg) < 110 else msg[:110] + "..."
        lines.append(f"| {r['class']} | {r['exit']} | {r['seconds']:.2f} | {r['peak_mb']:.0f} | "
                     f"{r['peak_mb'] - base['peak_mb']:+.0f} | {msg} |")
    worst = max(ref[1:], key=lambda r: r["seconds"])
    heavy = max(ref[1:], key=lambda r: r["peak_mb"])
    lines += ["", f"Slowest refusal: {worst['class']} ({worst['seconds']:.2f} s); largest peak: "
              f"{heavy['class']} ({heavy['peak_mb']:.0f} MB).", "",
              "### The corpus (tests/bad_input/cases), in-process (no start-up)", "",
              "| group | cases | slowest s | slowest case |", "|---|---:|---:|---|"]
    for g, e in sorted(groups.items()):
        lines.append(f"| {g} | {e['cases']} | {e['max_s']:.2f} | {e['slowest']} |")
    top = max(groups.values(), key=lambda e: e["max_s"])
    lines += ["", f"All {sum(e['cases'] for e in groups.values())} cases; the slowest, "
              f"{top['slowest']}, took {top['max_s']:.2f} s."]
    lines += ["", f"### Scene load time by size (target: 5 MiB in < {LOAD_S:g} s)", "",
              f"`load_scene` in process, median of {runs}, beside the same with the event reader "
              "switched off (every document composed into nodes with marks, as before "
              "`sec/yamlevents.py`; measured in the same run, so the ratio holds under the "
              "load), and libyaml's event stream alone through PyYAML (building nothing: the "
              "floor of the event reader); `secplan scene check` as a fresh process on the "
              "largest.", "",
              "| shape | MiB | bytes | load_scene s | node path s (before) | before / after "
              "| events alone s | secplan scene check s | peak RSS MB |",
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in load:
        cli = r.get("cli")
        lines.append(f"| {r['shape']} | {r['mib']:g} | {r['bytes']} | {r['median_s']:.2f} | "
                     f"{r['node_path_s']:.2f} | {r['node_path_s'] / r['median_s']:.1f}x | "
                     f"{r['events_only_s']:.2f} | "
                     + (f"{cli['seconds']:.2f} | {cli['peak_mb']:.0f} |" if cli else "- | - |"))
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="a few classes and small sizes; nothing written")
    ap.add_argument("--runs", type=int, default=3, help="load_scene runs per size (median)")
    args = ap.parse_args(argv)
    runs = 1 if args.quick else args.runs
    start_load = os.getloadavg()[0]
    print("refusals:", flush=True)
    ref = refusals(args.quick)
    print("corpus:", flush=True)
    groups = corpus(args.quick)
    print("scene loads:", flush=True)
    load = loads(args.quick, runs)
    bad = [r for r in ref[1:] if r["exit"] != 2]
    if bad:
        print(f"not refused with exit 2: {[r['class'] for r in bad]}", file=sys.stderr)
        return 1
    if args.quick:
        return 0
    loadavg = (start_load, os.getloadavg()[0])
    write_results("reliability", {"refusals": ref, "corpus": groups, "loads": load,
                                  "loadavg": loadavg})
    write_section("reliability", report(ref, groups, load, runs, loadavg))
    return 0


if __name__ == "__main__":
    sys.exit(main())
