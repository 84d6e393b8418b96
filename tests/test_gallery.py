"""``make gallery`` (docs/gallery.py) still runs and makes every picture the README shows."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from PIL import Image

ROOT = Path(__file__).resolve().parent.parent


def test_gallery_regenerates_every_picture(tmp_path):
    subprocess.run([sys.executable, str(ROOT / "docs" / "gallery.py"), "--out", str(tmp_path)],
                   check=True, capture_output=True, timeout=300)
    made = {p.name for p in tmp_path.iterdir()}
    committed = {p.name for p in (ROOT / "docs" / "gallery").iterdir() if p.name != "README.md"}
    assert committed <= made, f"committed but no longer made: {committed - made}"
    gif = Image.open(tmp_path / "drop_run.gif")
    assert gif.n_frames > 10
    assert (tmp_path / "board_onto_plate.svg").read_text().lstrip().startswith("<?xml")
