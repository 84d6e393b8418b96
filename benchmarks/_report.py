"""Write one benchmark's section of docs/benchmarks.md without touching the others.

Each benchmark owns the text between ``<!-- BEGIN name -->`` and ``<!-- END name -->``;
re-running it replaces only that block. The file is written atomically.
"""

from __future__ import annotations

import platform
import re
import subprocess
import sys
from datetime import datetime, timezone
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
REPORT = ROOT / "docs" / "benchmarks.md"
HEADER = (
    "# Benchmarks\n\n"
    "Every table below was written by the script named in its section; re-run that script to\n"
    "reproduce it. Figures are from the machine named in each section.\n"
)


OUTPUTS = ("docs/benchmarks.md", "docs/results/", "docs/img/")


def changed_sources(porcelain: list[str]) -> list[str]:
    """The paths of ``git status --porcelain`` lines that are not benchmark outputs.

    >>> changed_sources([" M docs/benchmarks.md", " M docs/results/a.json", " M sec/search.py", ""])
    ['sec/search.py']
    """
    return [ln[3:] for ln in porcelain if ln.strip() and not ln[3:].startswith(OUTPUTS)]


def commit_line() -> str:
    """``commit abc1234`` and, when the work tree differs from it, ``(dirty: N files)``.

    The benchmarks' own outputs (docs/benchmarks.md, docs/results/, docs/img/) do not count: a script
    that writes its results file before its section would otherwise call its own tree dirty."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
            capture_output=True, text=True).stdout.splitlines()
        dirty = changed_sources(dirty)
    except OSError:
        return "commit ?"
    return f"commit {commit or '?'}" + (f" (dirty: {len(dirty)} files)" if dirty else "")


def command_line() -> str:
    """The exact command that is running, as one would type it from the repository root."""
    args = [Path(sys.argv[0]).resolve().relative_to(ROOT).as_posix()
            if Path(sys.argv[0]).resolve().is_relative_to(ROOT) else sys.argv[0], *sys.argv[1:]]
    return "python " + " ".join(args)


def machine_line() -> str:
    """One line naming the machine, Python and commit, for the section header."""
    import os

    return (
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
        f"{commit_line()}, {datetime.now(timezone.utc):%Y-%m-%d}"
    )


def write_section(name: str, markdown: str) -> Path:
    """Replace (or append) the section ``name`` of docs/benchmarks.md with ``markdown``."""
    sys.path.insert(0, str(ROOT))
    from secplan.atomic import write_text

    text = REPORT.read_text(encoding="utf-8") if REPORT.exists() else HEADER
    block = f"<!-- BEGIN {name} -->\n{markdown.rstrip()}\n<!-- END {name} -->"
    pattern = re.compile(
        rf"<!-- BEGIN {re.escape(name)} -->.*?<!-- END {re.escape(name)} -->", re.DOTALL
    )
    if pattern.search(text):
        text = pattern.sub(lambda _m: block, text)
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    write_text(REPORT, text)
    return REPORT


def write_results(name: str, data: dict) -> Path:
    """Write the raw figures of one run to ``docs/results/<name>.json`` (atomically), with the
    exact command, machine and commit (dirty flag included), so that every figure quoted in
    the README or a note names the file and the command that regenerate it."""
    import json

    sys.path.insert(0, str(ROOT))
    from secplan.atomic import write_text

    out = ROOT / "docs" / "results" / f"{name}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    record = {"command": command_line(), "machine": machine_line(), **data}
    write_text(out, json.dumps(record, indent=1, default=str) + "\n")
    return out
