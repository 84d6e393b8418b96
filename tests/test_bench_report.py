"""benchmarks/_report.py: what a section header says about the tree it measured."""

from __future__ import annotations

import doctest
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import _report  # noqa: E402


def test_the_benchmarks_own_outputs_do_not_make_the_tree_dirty():
    lines = [" M docs/benchmarks.md", "M  docs/results/up_model_topk.json", " M pddl/up_model.py",
             "?? notes.txt"]
    assert _report.changed_sources(lines) == ["pddl/up_model.py", "notes.txt"]
    assert _report.changed_sources([" M docs/benchmarks.md"]) == []


def test_the_docstring_examples():
    assert doctest.testmod(_report).failed == 0


def _smoke_scripts(makefile: str) -> set[str]:
    """The benchmark scripts the Makefile's bench-smoke target runs with --quick."""
    import re

    body = makefile.split("\nbench-smoke:", 1)[1].split("\n\n", 1)[0]
    return set(re.findall(r"benchmarks/(\w+\.py) --quick", body))


def test_every_benchmark_script_has_a_smoke_run_in_ci():
    """A new script under benchmarks/ that bench-smoke (run by `make test`, so by CI) does not
    run could rot unseen: this fails until it is added."""
    scripts = {p.name for p in (ROOT / "benchmarks").glob("*.py") if not p.name.startswith("_")}
    smoke = _smoke_scripts((ROOT / "Makefile").read_text())
    assert scripts - smoke == set(), "add a --quick run of these to bench-smoke in the Makefile"
    assert smoke - scripts == set(), "bench-smoke runs scripts that are gone"


def test_the_smoke_list_is_read_from_the_target_only():
    text = ("bench:\n\tpython benchmarks/a.py --quick\n\nbench-smoke: setup\n"
            "\t$(BIN)/python benchmarks/b.py --quick --no-write > /dev/null\n"
            "\t$(BIN)/python benchmarks/c_d.py --quick\n\nlint:\n\tpython benchmarks/e.py --quick\n")
    assert _smoke_scripts(text) == {"b.py", "c_d.py"}
