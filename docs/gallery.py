"""Regenerate the pictures of docs/gallery/ (``make gallery``) with the same commands a user types.

Each picture is made by running ``secplan`` as a separate process - the commands are printed
as they run, and docs/gallery/README.md lists them - so the gallery shows exactly what the
commands produce on a fresh clone:

* ``drop_run.gif``, ``drop_run_sheet.png``, ``drop_run_failed.png``, ``drop_run_replan.png`` -
  ``secplan run examples/board_onto_plate.yaml --inject drop:red_apple --record DIR``;
* ``board_onto_plate.svg`` - ``secplan plan examples/board_onto_plate.yaml --render FILE``;
* ``perception_overlay.png`` - ``secplan geometry synth DIR --seed 3 --groups plate,beside,tower``
  then ``secplan perceive DIR --render FILE --truth DIR/truth.yaml``;
* ``cactus.svg`` - ``secplan suite generate --n 8 --seed 1 --max-objects 6 -o SUITE``,
  ``secplan crosscheck --suite SUITE --planners fast-downward-opt --results R.jsonl``, then
  ``secplan report R.jsonl --cactus FILE``.

    .venv/bin/python docs/gallery.py              # into docs/gallery/
    .venv/bin/python docs/gallery.py --out /tmp/g # elsewhere (the tests do this)
"""

from __future__ import annotations

import argparse
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def secplan(*args: str) -> None:
    """Run one secplan command from the repository root, printing it first."""
    exe = Path(sys.executable).with_name("secplan")
    print("$ secplan " + " ".join(shlex.quote(a) for a in args), flush=True)
    subprocess.run([str(exe), *args], check=True, cwd=ROOT, stdout=subprocess.DEVNULL)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "gallery",
                    help="folder for the pictures (default docs/gallery)")
    args = ap.parse_args()
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        rec = Path(tmp) / "drop_run"
        secplan("run", "examples/board_onto_plate.yaml", "--inject", "drop:red_apple", "--record", str(rec))
        copies = {"run.gif": "drop_run.gif", "contact_sheet.png": "drop_run_sheet.png"}
        copies[next(p.name for p in sorted(rec.glob("*_failed.png")))] = "drop_run_failed.png"
        copies[next(p.name for p in sorted(rec.glob("*_plan2.png")))] = "drop_run_replan.png"
        for src, dst in copies.items():
            shutil.copyfile(rec / src, out / dst)
        story = Path(tmp) / "board_onto_plate.svg"
        secplan("plan", "examples/board_onto_plate.yaml", "--render", str(story), "-q")
        shutil.copyfile(story, out / "board_onto_plate.svg")
        clouds = Path(tmp) / "clouds"
        secplan("geometry", "synth", str(clouds), "--seed", "3", "--groups", "plate,beside,tower")
        overlay = Path(tmp) / "perception_overlay.png"
        secplan("perceive", str(clouds), "--render", str(overlay), "--truth", str(clouds / "truth.yaml"))
        shutil.copyfile(overlay, out / "perception_overlay.png")
        suite, results = Path(tmp) / "suite", Path(tmp) / "run.jsonl"
        secplan("suite", "generate", "--n", "8", "--seed", "1", "--max-objects", "6", "-o", str(suite))
        secplan("crosscheck", "--suite", str(suite), "--planners", "fast-downward-opt", "--scheduler", "none",
                "--results", str(results), "--repro", str(Path(tmp) / "repro"))
        cactus = Path(tmp) / "cactus.svg"
        secplan("report", str(results), "--cactus", str(cactus))
        shutil.copyfile(cactus, out / "cactus.svg")
    print(f"wrote {len(list(out.iterdir()))} files to {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
