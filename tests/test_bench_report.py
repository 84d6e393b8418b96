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
