"""``secplan epf`` and its file formats: images, .npy, .csv, folders, and bad input."""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")
pytest.importorskip("numba")

from secplan.perception.epf import io as epf_io
from secplan.perception.epf import denoise

from secplan.cli.main import main
from secplan.errors import InputError


@pytest.fixture
def noisy_png(tmp_path):
    rng = np.random.default_rng(0)
    img = np.clip(rng.normal(100, 8, (30, 40, 3)), 0, 255).astype(np.uint8)
    img[:, 20:] += 80
    path = tmp_path / "noisy.png"
    assert cv2.imwrite(str(path), img)
    return path, img


def test_image_round_trip_equals_the_function(noisy_png, tmp_path, capsys):
    path, img = noisy_png
    out = tmp_path / "clean.png"
    assert main(["epf", str(path), "-o", str(out), "--window", "5", "--tau", "20"]) == 0
    written = cv2.imread(str(out), cv2.IMREAD_UNCHANGED)
    np.testing.assert_array_equal(written, denoise(img, 5, 20.0, channel_axis=-1))
    assert "clean.png" in capsys.readouterr().out


def test_default_output_goes_beside_the_input(noisy_png):
    path, _ = noisy_png
    assert main(["epf", str(path)]) == 0
    assert (path.parent / "noisy.epf.png").is_file()


def test_alpha_channel_is_kept(tmp_path):
    rng = np.random.default_rng(1)
    img = rng.integers(0, 255, (20, 20, 4), dtype=np.uint8)
    path = tmp_path / "rgba.png"
    cv2.imwrite(str(path), img)
    assert main(["epf", str(path), "-o", str(tmp_path / "o.png"), "--window", "4"]) == 0
    out = cv2.imread(str(tmp_path / "o.png"), cv2.IMREAD_UNCHANGED)
    np.testing.assert_array_equal(out[..., 3], img[..., 3])


def test_npy_volume_with_per_axis_window(tmp_path):
    x = np.random.default_rng(2).normal(0, 1, (8, 9, 10)).astype(np.float32)
    np.save(tmp_path / "v.npy", x)
    args = ["epf", str(tmp_path / "v.npy"), "-o", str(tmp_path / "o.npy"), "--window", "3,3,5"]
    assert main(args + ["--tau", "2"]) == 0
    out = np.load(tmp_path / "o.npy")
    assert out.dtype == np.float32
    np.testing.assert_array_equal(out, denoise(x, (3, 3, 5), 2.0))


def test_csv_columns_are_separate_signals_unless_channels(tmp_path):
    t = np.arange(120)
    table = np.c_[np.where(t < 60, 0.0, 80.0), np.sin(t / 9.0) * 40]
    table += np.random.default_rng(3).normal(0, 3, table.shape)
    src = tmp_path / "s.csv"
    src.write_text("step,sine\n" + "\n".join(f"{a:.17g},{b:.17g}" for a, b in table) + "\n")
    assert (
        main(["epf", str(src), "-o", str(tmp_path / "o.csv"), "--window", "11", "--tau", "30"]) == 0
    )
    data, header = epf_io.read_csv(tmp_path / "o.csv")
    assert header == ["step", "sine"]
    np.testing.assert_allclose(data[:, 0], denoise(table[:, 0], 11, 30.0))
    assert (
        main(
            [
                "epf",
                str(src),
                "-o",
                str(tmp_path / "j.csv"),
                "--window",
                "11",
                "--tau",
                "30",
                "--channel-axis",
                "1",
            ]
        )
        == 0
    )
    joint, _ = epf_io.read_csv(tmp_path / "j.csv")
    np.testing.assert_allclose(joint, denoise(table, 11, 30.0, channel_axis=1))


def test_folder_with_progress_and_a_bad_file(tmp_path, noisy_png, capsys):
    path, _ = noisy_png
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / "a.png").write_bytes(path.read_bytes())
    np.save(folder / "b.npy", np.arange(30.0))
    (folder / "broken.png").write_bytes(b"not an image")
    (folder / "notes.txt").write_text("ignored")
    rc = main(["epf", str(folder), "-o", str(tmp_path / "out"), "--window", "5",
               "--scheduler", "none"])
    captured = capsys.readouterr()
    assert rc == 2
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.png", "b.npy"]
    assert "broken.png: cannot decode this file as an image" in captured.err
    assert "filtered 2 of 3 files" in captured.out


def test_folder_on_a_local_cluster_writes_the_same_files_and_resumes(tmp_path, noisy_png, capsys):
    import json

    path, _ = noisy_png
    folder = tmp_path / "in"
    folder.mkdir()
    for k in range(3):
        (folder / f"a{k}.png").write_bytes(path.read_bytes())
    np.save(folder / "b.npy", np.arange(30.0))
    (folder / "broken.png").write_bytes(b"not an image")
    ref, out, res = tmp_path / "ref", tmp_path / "out", tmp_path / "r.jsonl"
    assert main(["epf", str(folder), "-o", str(ref), "--window", "5", "--scheduler", "none"]) == 2
    assert main(["epf", str(folder), "-o", str(out), "--window", "5", "--jobs", "2",
                 "--results", str(res)]) == 2
    assert "broken.png: cannot decode this file as an image" in capsys.readouterr().err
    names = sorted(p.name for p in ref.iterdir())
    assert names == sorted(p.name for p in out.iterdir()) and len(names) == 4
    assert all((ref / n).read_bytes() == (out / n).read_bytes() for n in names)
    recs = {r["task"]: r for r in map(json.loads, res.read_text().splitlines())}
    assert recs["broken.png"]["status"] == "error" and recs["a0.png"]["status"] == "ok"
    (out / "a1.png").unlink()
    lines = res.read_text().splitlines()
    res.write_text("\n".join(x for x in lines if '"a1.png"' not in x) + "\n")
    assert main(["epf", str(folder), "-o", str(out), "--window", "5", "--scheduler", "none",
                 "--resume", str(res)]) == 2  # broken.png is tried again, a1.png redone
    assert "filtered 4 of 5 files" in capsys.readouterr().out
    assert (out / "a1.png").read_bytes() == (ref / "a1.png").read_bytes()


def test_output_never_replaces_the_input_unless_asked(noisy_png, capsys):
    path, img = noisy_png
    assert main(["epf", str(path), "-o", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("secplan: error: -o:") and err.count("\n") == 1
    np.testing.assert_array_equal(cv2.imread(str(path)), img)
    assert main(["epf", str(path), "-o", str(path), "--overwrite-input", "--tau", "30"]) == 0
    assert not np.array_equal(cv2.imread(str(path)), img)


def test_folder_onto_itself_is_refused(noisy_png, capsys):
    path, _ = noisy_png
    assert main(["epf", str(path.parent), "-o", str(path.parent)]) == 2
    assert "is the input itself" in capsys.readouterr().err


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--window", "900"], "window: 900 is larger than the data along axis 0 (30 samples)"),
        (["--window", "a"], "--window: expected integers"),
        (["--window", "0"], "--window: sizes must be at least 1"),
        (["--tau", "-1"], "tau: must be a finite number >= 0"),
        (["--tau", "nan"], "tau: must be a finite number >= 0"),
        (["--smoothing-size", "4"], "smoothing_size: must be an odd"),
    ],
)
def test_bad_arguments_give_one_line_and_exit_2(noisy_png, tmp_path, capsys, extra, message):
    path, _ = noisy_png
    out = tmp_path / "o.png"
    assert main(["epf", str(path), "-o", str(out)] + extra) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_missing_and_unsupported_files(tmp_path, capsys):
    assert main(["epf", str(tmp_path / "nope.png")]) == 2
    assert "no such file or folder" in capsys.readouterr().err
    (tmp_path / "x.txt").write_text("1,2")
    assert main(["epf", str(tmp_path / "x.txt")]) == 2
    assert "unsupported file type '.txt'" in capsys.readouterr().err
    np.save(tmp_path / "a.npy", np.arange(10.0))
    assert main(["epf", str(tmp_path / "a.npy"), "-o", str(tmp_path / "a.png")]) == 2
    assert "cannot write array data as .png" in capsys.readouterr().err


def test_nan_in_npy_is_reported_with_the_file(tmp_path, capsys):
    np.save(tmp_path / "n.npy", np.array([1.0, np.nan, 3.0, 4.0]))
    assert main(["epf", str(tmp_path / "n.npy"), "--window", "3"]) == 2
    err = capsys.readouterr().err
    assert "n.npy: x: holds NaN or infinity (first at index 1)" in err


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "is empty"),
        ("a,b\n", "has a header but no data rows"),
        ("1,2\n3\n", ":2: has 1 columns, expected 2"),
        ("1,2\n3,x\n", ":2: column 2: 'x' is not a number"),
    ],
)
def test_bad_csv_names_file_and_line(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        epf_io.read_csv(path)
    assert message in str(err.value) and "bad.csv" in str(err.value)


def test_corrupt_npy_and_image(tmp_path):
    (tmp_path / "bad.npy").write_bytes(b"\x93NUMPY garbage")
    with pytest.raises(InputError, match="not a readable .npy array"):
        epf_io.read(tmp_path / "bad.npy")
    (tmp_path / "bad.jpg").write_bytes(b"")
    with pytest.raises(InputError, match="cannot decode"):
        epf_io.read(tmp_path / "bad.jpg")


def test_writes_are_atomic(tmp_path):
    epf_io.write_npy(tmp_path / "a.npy", np.arange(5))
    epf_io.write_csv(tmp_path / "a.csv", np.arange(6.0).reshape(3, 2), ["p", "q"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "a.npy"]
    assert (tmp_path / "a.csv").read_text() == "p,q\n0,1\n2,3\n4,5\n"


def test_help_lists_examples(capsys):
    with pytest.raises(SystemExit):
        main(["epf", "--help"])
    assert "secplan epf noisy.png -o clean.png" in capsys.readouterr().out


@pytest.mark.parametrize("folder", [False, True])
def test_a_bad_output_fails_before_any_work(noisy_png, tmp_path, capsys, monkeypatch, folder):
    """-o is checked (check_writable) before an input is read or filtered: nothing of the
    work happens, and nothing is left behind."""
    path, _ = noisy_png
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    read = []
    monkeypatch.setattr(epf_io, "read", lambda *a, **k: read.append(a) or pytest.fail("read"))
    src = path.parent if folder else path
    target = blocker / ("out" if folder else "clean.png")
    before = sorted(tmp_path.rglob("*"))
    assert main(["epf", str(src), "-o", str(target)]) == 2
    err = capsys.readouterr().err
    assert "a_file" in err and "is a file" in err and err.count("\n") == 1
    assert read == [] and sorted(tmp_path.rglob("*")) == before


# -- issue 29: the no-op warning, --tau auto, --reading, --json ----------------------------------
@pytest.fixture
def very_noisy_png(tmp_path):
    """A grey-level-128 picture with a step and Gaussian noise sigma 35: tau 10 is far too
    small for it (every 10 x 10 subwindow is an 'edge')."""
    rng = np.random.default_rng(5)
    img = np.full((60, 80, 3), 90.0)
    img[:, 40:] = 170.0
    img = np.clip(np.rint(img + rng.normal(0, 35, img.shape)), 0, 255).astype(np.uint8)
    path = tmp_path / "very_noisy.png"
    assert cv2.imwrite(str(path), img)
    return path, img


def test_a_run_that_changes_nothing_says_so_on_one_line(very_noisy_png, tmp_path, capsys):
    import json

    path, _ = very_noisy_png
    out = tmp_path / "o.png"
    assert main(["epf", str(path), "-o", str(out), "--tau", "10", "--json"]) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert report["changed_fraction"] < 1e-3 and report["tau"] == 10.0
    assert 30 < report["noise"]["sigma"] < 40  # sigma 35, a little less after clipping
    err = captured.err
    assert err.count("\n") == 1 and err.startswith("secplan: warning: tau 10 changed only")
    assert f"estimated noise sigma {report['noise']['sigma']:.3g}" in err
    assert f"try --tau {report['noise']['tau']:.3g}" in err
    assert report["warning"] in err


def test_tau_auto_picks_tau_from_the_noise_and_does_its_work(very_noisy_png, tmp_path, capsys):
    import json

    from secplan.perception.epf.noise import estimate_noise

    path, img = very_noisy_png
    out = tmp_path / "o.png"
    assert main(["epf", str(path), "-o", str(out), "--tau", "auto", "--json"]) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert captured.err == "" and report["warning"] is None and report["tau_auto"]
    assert report["tau"] == pytest.approx(estimate_noise(img, 10, channel_axis=-1).tau)
    assert report["changed_fraction"] > 0.5
    np.testing.assert_array_equal(cv2.imread(str(out)),
                                  denoise(img, 10, report["tau"], channel_axis=-1))
    assert main(["epf", str(path), "-o", str(out), "--tau", "auto", "--force"]) == 0
    line = capsys.readouterr().out
    assert f"tau auto {report['tau']:.3g}" in line and "% of the samples changed" in line


def test_the_reading_option_selects_the_weight(noisy_png, tmp_path):
    path, img = noisy_png
    for reading in ("literal", "centre", "delta-m"):
        out = tmp_path / f"{reading}.png"
        assert main(["epf", str(path), "-o", str(out), "--tau", "30", "--reading", reading, "--force"]) == 0
        np.testing.assert_array_equal(
            cv2.imread(str(out)), denoise(img, 10, 30.0, channel_axis=-1, reading=reading))


def test_help_names_the_literal_equation(capsys):
    with pytest.raises(SystemExit):
        main(["epf", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "'literal', each sample's own distance: the thesis's literal Eq. 2.9" in text
    assert "--tau auto" in text


def test_a_folder_run_warns_per_file_and_json_carries_the_changed_fraction(
    very_noisy_png, tmp_path, capsys
):
    import json

    path, _ = very_noisy_png
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / "a.png").write_bytes(path.read_bytes())
    rc = main(["epf", str(folder), "-o", str(tmp_path / "out"), "--tau", "10", "--json",
               "--scheduler", "none"])
    captured = capsys.readouterr()
    assert rc == 0
    assert "secplan: warning: a.png: tau 10 changed only" in captured.err
    (record,) = json.loads(captured.out)["files"]
    assert record["changed_fraction"] < 1e-3


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--tau", "often"], "argument --tau: expected a number or 'auto', got 'often'"),
        (["--reading", "loose"], "argument --reading: invalid choice: 'loose'"),
    ],
)
def test_bad_tau_and_reading_are_usage_errors_of_one_line(noisy_png, tmp_path, capsys, extra,
                                                         message):
    path, _ = noisy_png
    out = tmp_path / "o.png"
    with pytest.raises(SystemExit) as caught:
        main(["epf", str(path), "-o", str(out)] + extra)
    err = capsys.readouterr().err
    assert caught.value.code == 2 and message in err and err.count("\n") == 1
    assert not out.exists()


def test_a_negative_tau_is_refused_before_anything_is_written(noisy_png, tmp_path, capsys):
    path, _ = noisy_png
    out = tmp_path / "o.png"
    assert main(["epf", str(path), "-o", str(out), "--tau", "-3", "--json"]) == 2
    captured = capsys.readouterr()
    assert "tau: must be a finite number >= 0" in captured.err and captured.out == ""
    assert captured.err.count("\n") == 1 and not out.exists()
