"""The bad-input corpus: every case must fail cleanly.

Each folder under ``cases/`` is one bad input (see ``README.md``). All cases run in one
subprocess (``runner.py``: 500 MiB more address space than the imports need, 5 s per
case); here every case is checked for

* the expected exit code (2 for bad input; 1 for a well-formed input that is a wrong plan
  or an ontology with lint problems);
* for exit 2: exactly one line on stderr, ``secplan...: error: ...``, matching the case's
  pattern (which names the file, line, field or argument); for exit 1: the pattern on stdout
  and nothing on stderr;
* no traceback, no crash, no timeout;
* nothing written: the case folder is the same before and after.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

HERE = Path(__file__).parent
CASES = HERE / "cases"
NAMES = sorted(p.name for p in CASES.iterdir() if (p / "case.yaml").is_file())
ERROR_LINE = re.compile(r"^secplan( [a-z-]+)*: error: \S")


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> dict[str, dict]:
    """Run the whole corpus once in the bounded runner process, on a private copy of the
    case folders (pytest-xdist runs this fixture once per worker: two runs in the same
    folders would see each other's output folders come and go)."""
    import shutil

    work = tmp_path_factory.mktemp("corpus")
    cases = work / "cases"
    shutil.copytree(CASES, cases)
    out = work / "results.jsonl"
    budget = 60 + 6 * len(NAMES)
    proc = subprocess.run([sys.executable, str(HERE / "runner.py"), str(cases), str(out)],
                          capture_output=True, text=True, timeout=budget)
    got = {}
    if out.exists():
        for line in out.read_text(encoding="utf-8").splitlines():
            r = json.loads(line)
            got[r["name"]] = r
    if proc.returncode != 0:
        missing = [n for n in NAMES if n not in got]
        pytest.fail(f"the runner died (exit {proc.returncode}) at case "
                    f"{missing[0] if missing else '?'}: {proc.stderr[-2000:]}")
    return got


def test_the_corpus_is_large():
    assert len(NAMES) >= 500, len(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_case(name: str, results: dict[str, dict]) -> None:
    spec = yaml.safe_load((CASES / name / "case.yaml").read_text(encoding="utf-8"))
    r = results[name]
    assert not r["crash"], f"{name}: crashed\n{r['crash']}"
    assert "Traceback" not in r["stderr"] + r["stdout"], r["stderr"] + r["stdout"]
    assert r["seconds"] < 5, f"{name}: took {r['seconds']:.1f} s"
    assert r["code"] == spec["exit"], (f"{name}: exit {r['code']}, expected {spec['exit']}\n"
                                       f"stdout: {r['stdout'][-800:]}\nstderr: {r['stderr'][-800:]}")
    pattern = re.compile(spec["message"])
    if spec["exit"] == 2:
        lines = r["stderr"].splitlines()
        assert len(lines) == 1, f"{name}: expected one line on stderr, got {lines}"
        assert ERROR_LINE.match(lines[0]), lines[0]
        assert pattern.search(lines[0]), f"{name}: {lines[0]!r} does not match {spec['message']!r}"
    else:
        assert r["stderr"] == "", r["stderr"]
        assert pattern.search(r["stdout"]), f"{name}: {r['stdout']!r} lacks {spec['message']!r}"
    assert r["changed"] == [], f"{name}: wrote or changed {r['changed']}"
