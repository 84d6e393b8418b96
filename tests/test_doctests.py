"""The docstring examples run: every module of the installed packages that shows ``>>>``
examples is doctested here, under its ``secplan.*`` name (the package-dir mapping of
pyproject makes pytest's own ``--doctest-modules`` import the folders under the wrong names).
"""

from __future__ import annotations

import doctest
import importlib
import importlib.util
import pkgutil

import pytest

PACKAGES = ("secplan", "secplan.sec", "secplan.pddl", "secplan.geometry", "secplan.perception",
            "secplan.robot", "secplan.ontology")


def _modules() -> list[str]:
    names = []
    for pkg_name in PACKAGES:
        pkg = importlib.import_module(pkg_name)
        for info in pkgutil.walk_packages(pkg.__path__, prefix=f"{pkg_name}."):
            if info.name.startswith("secplan.cli"):
                continue  # the CLI has no examples of its own; its modules are argparse wiring
            names.append(info.name)
    return sorted(set(names))


def _with_examples(name: str) -> bool:
    spec = importlib.util.find_spec(name)
    origin = spec.origin if spec else None
    if not origin or not origin.endswith(".py"):
        return False
    with open(origin, encoding="utf-8") as fh:
        return ">>> " in fh.read()


MODULES = [m for m in _modules() if _with_examples(m)]


def test_the_examples_were_found():
    assert len(MODULES) >= 10, MODULES  # a broken walk must not pass by testing nothing


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                             verbose=False, report=True)
    assert result.attempted > 0, f"{name}: no example ran"
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed"

