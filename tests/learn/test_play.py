"""``secplan play``: random play in the kinematic cell, recorded as JSONL traces."""

from __future__ import annotations

import json

from secplan.cli.main import main
from secplan.robot.play import episode_seeds, play_episode


def test_the_same_seed_plays_the_same_episode(ontology):
    a = play_episode(1_234_567_890, ontology, steps=3, tries=3)
    b = play_episode(1_234_567_890, ontology, steps=3, tries=3)
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
    assert a["attempts"] and all(len(t["frames"]) >= 2 for t in a["attempts"])


def test_play_records_failures_that_change_nothing(episodes):
    """Failed attempts are recorded; the world after one equals the world before it."""
    failed = [t for ep in episodes for t in ep["attempts"] if not t["ok"] and "broken" not in t]
    ok = [t for ep in episodes for t in ep["attempts"] if t["ok"]]
    assert failed and ok

    def world(fr):
        return sorted(p for p in fr["touch"] if "hand" not in p), fr["absent"]

    for t in failed:
        if "does not yield" in t.get("error", ""):
            assert world(t["frames"][0]) == world(t["frames"][-1]), t["error"]
    # every keyframe after a primitive is there, with its primitive
    for t in ok:
        assert len(t["frames"]) == len(t["primitives"]) + 1


def test_cli_writes_one_episode_a_line_and_resumes(tmp_path, capsys):
    out = tmp_path / "traces"
    assert main(["play", "--episodes", "2", "--seed", "5", "--steps", "2", "-o", str(out)]) == 0
    first = (out / "episodes.jsonl").read_text().splitlines()
    assert [json.loads(s)["seed"] for s in first] == episode_seeds(5, 2)
    # again without --resume or --force: refused, nothing changed
    assert main(["play", "--episodes", "2", "--seed", "5", "-o", str(out)]) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert main(["play", "--episodes", "3", "--seed", "5", "--steps", "2", "-o", str(out),
                 "--resume"]) == 0
    again = (out / "episodes.jsonl").read_text().splitlines()
    assert again[:2] == first and len(again) == 3
    assert "2 kept" in capsys.readouterr().out


def test_resume_with_another_seed_is_one_line_exit_2(tmp_path, capsys):
    out = tmp_path / "traces"
    assert main(["play", "--episodes", "1", "--seed", "5", "--steps", "1", "-o", str(out)]) == 0
    capsys.readouterr()
    assert main(["play", "--episodes", "2", "--seed", "6", "-o", str(out), "--resume"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "episodes.jsonl:1" in err and "seed" in err


def test_bad_counts_are_refused(tmp_path, capsys):
    assert main(["play", "--episodes", "-1", "-o", str(tmp_path / "t")]) == 2
    assert "--episodes" in capsys.readouterr().err
    assert not (tmp_path / "t").exists()


def test_dask_play_writes_the_same_traces(tmp_path):
    """--scheduler local: the same lines, in episode order, as playing in this process."""
    here, dask = tmp_path / "here", tmp_path / "dask"
    common = ["play", "--episodes", "4", "--seed", "9", "--steps", "2"]
    assert main(common + ["-o", str(here)]) == 0
    assert main(common + ["-o", str(dask), "--scheduler", "local", "--jobs", "2"]) == 0
    assert (here / "episodes.jsonl").read_text() == (dask / "episodes.jsonl").read_text()


def test_episodes_are_written_in_episode_order_whatever_finishes_first(monkeypatch, tmp_path):
    import contextlib

    from secplan import scaleout

    class Backwards:  # finishes the last episode first
        def run(self, tasks):
            for t in reversed(list(tasks)):
                yield scaleout._record(t, scaleout._call(t.fn, t.args))

    monkeypatch.setattr(scaleout, "executor",
                        lambda *a, **k: contextlib.nullcontext(Backwards()))
    out = tmp_path / "t"
    assert main(["play", "--episodes", "3", "--seed", "9", "--steps", "1", "-o", str(out)]) == 0
    seeds = [json.loads(s)["seed"] for s in (out / "episodes.jsonl").read_text().splitlines()]
    assert seeds == episode_seeds(9, 3)


def test_a_bad_scheduler_is_one_line_exit_2(tmp_path, capsys):
    assert main(["play", "--episodes", "1", "-o", str(tmp_path / "t"), "--scheduler", "x"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--scheduler" in err
    assert not (tmp_path / "t").exists()
