"""Run bad-input corpus cases through ``secplan.cli.main.main`` in one bounded process.

Usage: ``python runner.py CASES_DIR RESULTS.jsonl [NAME ...]``.

Each case folder holds its input files and ``case.yaml`` (``argv``, ``exit``, ``message``;
see ``tests/bad_input/README.md``). This process imports the heavy libraries once, then
limits its own address space to what it uses plus :data:`MEMORY_BUDGET` (500 MiB), so a case
that tries to allocate gigabytes fails instead of swapping the machine; every case runs with a
wall-clock alarm of :data:`CASE_SECONDS`. File descriptors 1 and 2 are redirected per case
so that output written by C libraries (open3d's readers) is captured too. One JSON line per
case is appended to RESULTS as soon as the case ends, so a crash of the process still shows
which case was running.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

MEMORY_BUDGET = 500 * 1024 * 1024
CASE_SECONDS = 5

REPO = Path(__file__).resolve().parents[2]


class CaseTimeout(Exception):
    """The case ran past :data:`CASE_SECONDS`."""


def _alarm(signum, frame):  # noqa: ARG001 - signal handler signature
    raise CaseTimeout(f"ran longer than {CASE_SECONDS} s")


def _preimport() -> None:
    """Import what the commands import lazily, before the memory limit is set."""
    import numpy  # noqa: F401
    import yaml  # noqa: F401
    import jsonschema  # noqa: F401
    import rich.console  # noqa: F401

    for name in ("open3d", "cv2", "matplotlib.pyplot", "scipy.spatial", "unified_planning.shortcuts"):
        try:
            __import__(name)
        except Exception:  # an extra that is not installed: its cases say so themselves
            pass
    _warm_up_epf()


def _warm_up_epf() -> None:
    """Filter one small image once, so that numba's compilation of the EPF kernels (seconds,
    once per process) is not counted against the first epf case's time limit."""
    import contextlib
    import io

    from secplan.cli.main import main

    with tempfile.TemporaryDirectory() as tmp:
        img = Path(tmp) / "warm.csv"
        img.write_text("".join(",".join(str((i * j) % 7) for j in range(24)) + "\n"
                               for i in range(24)))
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            try:
                main(["epf", str(img), "-o", str(Path(tmp) / "out.csv")])
            except BaseException:  # noqa: BLE001 - no perception extra: its cases say so
                pass


def _vm_bytes() -> int:
    """This process's current virtual memory size (Linux), 0 if unknown."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """Every path under ``folder`` with its size and modification time."""
    out = {}
    for p in sorted(folder.rglob("*")):
        st = p.lstat()
        out[str(p.relative_to(folder))] = (st.st_size if p.is_file() else -1, st.st_mtime_ns)
    return out


def expand(token: str) -> str:
    """``{examples}`` and ``{repo}`` in an argument -> the repository's folders."""
    return token.replace("{examples}", str(REPO / "examples")).replace("{repo}", str(REPO))


def run_case(case_dir: Path) -> dict:
    """Run one case; return what it did (exit code, output, crash, changed files)."""
    import yaml

    from secplan.cli.main import main

    spec = yaml.safe_load((case_dir / "case.yaml").read_text(encoding="utf-8"))
    argv = [expand(str(a)) for a in spec["argv"]]
    env = {str(k): str(v) for k, v in (spec.get("env") or {}).items()}
    saved_env = {k: os.environ.get(k) for k in env}
    os.environ.update(env)  # a case's read limits (SECPLAN_MAX_*), restored after it
    before = snapshot(case_dir)
    out_f = tempfile.TemporaryFile(mode="w+b")
    err_f = tempfile.TemporaryFile(mode="w+b")
    saved = os.dup(1), os.dup(2)
    cwd = os.getcwd()
    code: int | None = None
    crash = ""
    t0 = time.perf_counter()
    try:
        os.chdir(case_dir)
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(out_f.fileno(), 1)
        os.dup2(err_f.fileno(), 2)
        signal.alarm(CASE_SECONDS)
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
        finally:
            signal.alarm(0)
    except BaseException:  # noqa: BLE001 - anything else is what the corpus exists to catch
        crash = traceback.format_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])
        os.chdir(cwd)
        for k, v in saved_env.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    seconds = time.perf_counter() - t0
    out_f.seek(0)
    err_f.seek(0)
    after = snapshot(case_dir)
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    return {"name": case_dir.name, "argv": argv, "code": code, "crash": crash,
            "stdout": out_f.read().decode("utf-8", "replace"),
            "stderr": err_f.read().decode("utf-8", "replace"),
            "seconds": seconds, "changed": changed}


def main(argv: list[str]) -> int:
    cases_dir, results = Path(argv[0]), Path(argv[1])
    names = argv[2:] or sorted(p.name for p in cases_dir.iterdir() if (p / "case.yaml").is_file())
    os.environ.setdefault("MPLBACKEND", "Agg")
    _preimport()
    from secplan.cli.main import build_parser

    build_parser()  # load every plugin's register() before the limit, as the CLI would
    limit = _vm_bytes() + MEMORY_BUDGET
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    signal.signal(signal.SIGALRM, _alarm)
    with open(results, "a", encoding="utf-8") as fh:
        for name in names:
            res = run_case(cases_dir / name)
            fh.write(json.dumps(res) + "\n")
            fh.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
