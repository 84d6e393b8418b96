"""Check the import contracts of ``pyproject.toml`` (``[tool.importlinter]``) with import-linter.

``python tools/lint_imports.py`` (run by ``make test`` and ``make lint``) exits 0 when every
contract is kept and 1, listing each broken one with the importing file and line, when not;
``--root DIR`` checks another source tree with the same layout (the tests inject a bad import
into a copy).

Why a wrapper and not plain ``lint-imports``: the top-level folders are subpackages of
``secplan`` only through ``[tool.setuptools.package-dir]`` (``sec/`` is ``secplan.sec``),
and import-linter's graph builder (grimp) finds a package's modules by walking its folder, so
it would see only ``secplan/`` itself. This script lays out ``secplan`` as Python sees it -
a temporary folder of symbolic links, one per entry of ``secplan/`` and one per mapped
subpackage, read from ``pyproject.toml`` - and runs import-linter on that. Nothing is copied,
so the files and lines in a report are the real ones.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10: the same parser as a package (import-linter needs it)
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]


def package_dirs(pyproject: dict) -> dict[str, str]:
    """``{"secplan.sec": "sec", ...}``: each package of the root package that lives in a folder
    of its own (``[tool.setuptools.package-dir]``), outermost first."""
    mapping = pyproject["tool"]["setuptools"].get("package-dir", {})
    return dict(sorted(mapping.items(), key=lambda kv: kv[0].count(".")))


def stage(root: Path, dest: Path) -> Path:
    """Lay out the root package of ``root``'s pyproject as Python imports it, under ``dest``
    (symbolic links); return the folder to put on ``sys.path``."""
    pyproject = tomllib.loads((root / "pyproject.toml").read_text())
    top = pyproject["tool"]["importlinter"]["root_package"]
    pkg = dest / top
    pkg.mkdir(parents=True)
    for entry in (root / top).iterdir():
        if entry.name != "__pycache__":
            (pkg / entry.name).symlink_to(entry)
    for name, folder in package_dirs(pyproject).items():
        parts = name.split(".")
        if parts[0] != top:
            raise SystemExit(f"pyproject.toml: package-dir {name!r} is outside {top!r}")
        link = dest.joinpath(*parts)
        target = (root / folder).resolve()
        if link.exists() or link.is_symlink():
            # a package inside an already linked folder: it must be that folder's subfolder
            if link.resolve() != target:
                raise SystemExit(f"pyproject.toml: package-dir {name!r} = {folder!r} is not "
                                 f"the folder {link.resolve()} its parent package gives it")
            continue
        link.symlink_to(target)
    return dest


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=ROOT,
                        help="source tree with pyproject.toml (default: this repository)")
    args = parser.parse_args(argv)
    root = args.root.resolve()
    lint = Path(sys.executable).with_name("lint-imports")
    with tempfile.TemporaryDirectory(prefix="secplan-imports-") as tmp:
        path = stage(root, Path(tmp))
        env = dict(os.environ, PYTHONPATH=str(path))
        # no cache: the staged folder is new on every run, and the graph takes about a second
        run = subprocess.run([str(lint), "--no-cache", "--no-logo", str(root / "pyproject.toml")],
                             cwd=tmp, env=env)
    return run.returncode


if __name__ == "__main__":
    sys.exit(main())
