"""``secplan suite generate``: today's suites byte for byte, --family/--objects, bad values."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest
import yaml
from secplan.sec.scene import load_scene

from secplan.cli.main import main


def _folder_digest(folder: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(folder.iterdir()):
        h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


# Written by the command of commit 24d58f4 (before --family/--objects existed).
@pytest.mark.parametrize("argv,digest", [
    (["--n", "12", "--seed", "5"], "c5e255b8fca14c3a"),
    (["--n", "12", "--seed", "5", "--max-objects", "10"], "19fcede64b53848e"),
])
def test_default_suites_are_the_files_they_always_were(tmp_path, argv, digest):
    assert main(["suite", "generate", *argv, "-o", str(tmp_path)]) == 0
    assert _folder_digest(tmp_path) == digest


def test_family_and_objects_write_loadable_scale_scenes(tmp_path, capsys):
    argv = ["suite", "generate", "--n", "8", "--seed", "3", "--family", "tray_towers,nested",
            "--objects", "20-38", "-o", str(tmp_path)]
    assert main(argv) == 0
    assert "wrote 8 problems" in capsys.readouterr().out
    man = yaml.safe_load((tmp_path / "suite.yaml").read_text())
    assert man["families"] == ["tray_towers", "nested"] and man["objects"] == [20, 38]
    for k, e in enumerate(man["problems"]):
        assert e["scene"].split("-")[1] == ["tray_towers", "nested"][k % 2]
        scene = load_scene(tmp_path / e["scene"])
        assert 20 <= len(scene.names) <= 38 and scene.goal == e["goal"]
    again = tmp_path / "again"
    assert main(argv[:-1] + [str(again)]) == 0
    assert all((again / p.name).read_bytes() == p.read_bytes()
               for p in tmp_path.iterdir() if p.is_file())


def test_a_single_object_count(tmp_path):
    assert main(["suite", "generate", "--n", "5", "--family", "tower", "--objects", "8",
                 "-o", str(tmp_path)]) == 0
    man = yaml.safe_load((tmp_path / "suite.yaml").read_text())
    assert all(len(load_scene(tmp_path / e["scene"]).names) == 8 for e in man["problems"])


@pytest.mark.parametrize("argv,flag", [
    (["--family", "pyramid"], "--family"),
    (["--family", "tower,,nested"], "--family"),
    (["--objects", "10-x"], "--objects"),
    (["--objects", "40-10"], "--objects"),
    (["--objects", "20-40"], "--objects"),          # the old families take 3-16
    (["--family", "nested", "--objects", "3-8"], "--objects"),
    (["--objects", "10", "--max-objects", "12"], "--objects"),
    (["--max-objects", "20"], "--max-objects"),
])
def test_bad_values_exit_2_naming_the_flag(tmp_path, capsys, argv, flag):
    out = tmp_path / "out"
    assert main(["suite", "generate", "--n", "3", *argv, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"secplan: error: {flag}:")
    assert not out.exists()


def test_large_suites_show_progress(tmp_path, monkeypatch):
    from secplan import progress
    from secplan.pddl import cli

    advanced = []
    real = progress.Counter.__call__
    monkeypatch.setattr(progress, "_enabled", lambda enabled: True)  # draw as on a terminal
    monkeypatch.setattr(progress.Counter, "__call__",
                        lambda self, n=1, **kw: (advanced.append(n), real(self, n, **kw)))
    monkeypatch.setattr(cli, "PROGRESS_OVER", 4)
    assert main(["suite", "generate", "--n", "5", "-o", str(tmp_path / "a")]) == 0
    assert len(advanced) == 5
    assert main(["suite", "generate", "--n", "4", "-o", str(tmp_path / "b")]) == 0
    assert len(advanced) == 5  # small suites: no bar


def test_help_shows_the_new_examples(capsys):
    with pytest.raises(SystemExit):
        main(["suite", "generate", "--help"])
    out = capsys.readouterr().out
    assert "--family tray_towers,nested --objects 20-38" in out and "--objects LOW-HIGH" in out
