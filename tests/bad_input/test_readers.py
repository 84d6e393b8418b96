"""secplan.readers: regular files only, a limit per kind, image sizes from the header."""

from __future__ import annotations

import os
import struct
import time
import zlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from secplan import readers
from secplan.errors import InputError


def png_header(width: int, height: int) -> bytes:
    """The first bytes of a PNG promising ``width`` x ``height`` (no pixel data)."""
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    chunk = b"IHDR" + ihdr
    return (b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + chunk
            + struct.pack(">I", zlib.crc32(chunk)))


def jpeg_header(width: int, height: int) -> bytes:
    """SOI, an APP0 segment and a SOF0 frame header promising ``width`` x ``height``."""
    app0 = b"\xff\xe0" + struct.pack(">H", 16) + b"JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00"
    sof = b"\xff\xc0" + struct.pack(">HBHHB", 11, 8, height, width, 1) + b"\x01\x11\x00"
    return b"\xff\xd8" + app0 + sof


@pytest.mark.parametrize("special", ["/dev/zero", "/dev/null"])
def test_a_device_is_refused_before_it_is_opened(special):
    t0 = time.perf_counter()
    with pytest.raises(InputError, match=rf"^{special}: is a device, expected"):
        readers.read_bytes(special, "yaml")
    assert time.perf_counter() - t0 < 0.5


def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match=r"is a named pipe \(FIFO\)"):
        readers.read_text(fifo, "yaml")  # opening it would block: no writer


def test_a_folder_and_a_missing_file(tmp_path):
    with pytest.raises(InputError, match="is a folder"):
        readers.read_bytes(tmp_path, "text")
    with pytest.raises(InputError, match="no such file"):
        readers.read_bytes(tmp_path / "nope", "text")


def test_the_limit_is_the_environment_variable(tmp_path, monkeypatch):
    f = tmp_path / "s.yaml"
    f.write_text("a: " + "x" * 2000 + "\n")
    assert readers.read_text(f, "yaml").startswith("a: x")
    monkeypatch.setenv("SECPLAN_MAX_YAML_BYTES", "1K")
    with pytest.raises(InputError, match=r"2\.0 KiB is larger than the limit of 1 KiB .*"
                       r"set SECPLAN_MAX_YAML_BYTES to raise it"):
        readers.read_text(f, "yaml")
    monkeypatch.setenv("SECPLAN_MAX_YAML_BYTES", "lots")
    with pytest.raises(InputError, match=r"^SECPLAN_MAX_YAML_BYTES: expected a whole number"):
        readers.read_text(f, "yaml")


@given(st.integers(1, 10**6), st.sampled_from(["", "K", "M", "G"]))
def test_parse_size_scales_by_the_suffix(n, suffix):
    scale = {"": 1, "K": 1024, "M": 1024**2, "G": 1024**3}[suffix]
    assert readers.parse_size(f"{n}{suffix}") == n * scale
    assert readers.parse_size(f"{n}{suffix}", binary=False) == n * (1000 ** " KMG".index(suffix or " "))


def test_a_binary_or_latin1_file_is_one_line(tmp_path):
    (tmp_path / "b").write_bytes(b"a: 1\n\x00\x01")
    (tmp_path / "l").write_bytes("a: caf\xe9\n".encode("latin-1"))
    with pytest.raises(InputError, match="a binary file"):
        readers.read_text(tmp_path / "b", "yaml")
    with pytest.raises(InputError, match=r"not a UTF-8 text file \(byte 0xe9 on line 1\)"):
        readers.read_text(tmp_path / "l", "yaml")


def test_results_lines_are_bounded_and_binary_is_refused(tmp_path, monkeypatch):
    f = tmp_path / "r.jsonl"
    f.write_bytes(b'{"task": 1}\n' + b"x" * 5000 + b"\n")
    monkeypatch.setenv("SECPLAN_MAX_LINE_BYTES", "1K")
    lines = readers.iter_lines(f)
    assert next(lines)[:2] == (1, '{"task": 1}\n')
    with pytest.raises(InputError, match=r"r\.jsonl:2: a line longer than the limit"):
        next(lines)
    f.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    with pytest.raises(InputError, match=r"r\.jsonl:1: not UTF-8 text \(a binary file\?\)"):
        list(readers.iter_lines(f))


@given(st.integers(1, 60000), st.integers(1, 60000))
@settings(max_examples=50)
def test_image_size_is_read_from_png_and_jpeg_headers(w, h):
    assert readers.image_size(png_header(w, h)) == (w, h)
    assert readers.image_size(jpeg_header(w, h)) == (w, h)


def test_an_image_whose_header_promises_too_many_pixels_is_refused_unread(tmp_path):
    big = tmp_path / "big.png"
    big.write_bytes(png_header(20000, 20000) + b"\x00" * 100)
    t0 = time.perf_counter()
    with pytest.raises(InputError, match=r"20000x20000 = 400,000,000 pixels is larger than the "
                       r"limit of 64,000,000 pixels .*SECPLAN_MAX_IMAGE_PIXELS"):
        readers.read_image_bytes(big)
    assert time.perf_counter() - t0 < 0.5


def test_a_real_image_passes(tmp_path):
    cv2 = pytest.importorskip("cv2")
    f = tmp_path / "ok.png"
    img = (np.arange(120 * 80) % 251).astype(np.uint8).reshape(80, 120)
    cv2.imwrite(str(f), img)
    assert readers.image_size(f.read_bytes()[:64]) == (120, 80)
    assert readers.read_image_bytes(f) == f.read_bytes()
    g = tmp_path / "ok.jpg"
    cv2.imwrite(str(g), img)
    assert readers.image_size(g.read_bytes()) == (120, 80)


@pytest.mark.parametrize("head", [b"\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDX", b"\xff\xd8\x00\x00\x00"])
def test_a_garbled_header_is_one_line(tmp_path, head):
    f = tmp_path / "x.png"
    f.write_bytes(head + b"\x00" * 40)
    with pytest.raises(InputError, match=r"x\.png: cannot decode this file as an image"):
        readers.read_image_bytes(f)


def test_check_count_names_the_variable():
    with pytest.raises(InputError, match=r"c\.ply: 25,000,000 points is larger than the limit of "
                       r"20,000,000 points .*SECPLAN_MAX_CLOUD_POINTS"):
        readers.check_count("cloud", 25_000_000, "c.ply", noun="25,000,000 points")
    readers.check_count("cloud", 1000, "c.ply")


# --- a FIFO or a device where a file or folder is expected: what it is, never "no such file"

@pytest.mark.parametrize("argv, message", [
    (["perceive", "{p}"], r"is a named pipe \(FIFO\), expected a point cloud file"),
    (["evo", "run", "{p}", "-o", "{d}/o.txt"], r"is a named pipe \(FIFO\), expected a data set folder"),
    (["crosscheck", "{p}", "--scheduler", "none"], r"is a named pipe \(FIFO\), expected a YAML file"),
    (["epf", "{d}/frames", "-o", "{d}/out", "--resume", "{p}", "--scheduler", "none"],
     r"is a named pipe \(FIFO\)"),
    (["crosscheck", "--suite", "{d}/suite", "--scheduler", "none"],
     r"problems\[0\]\.scene: '.*p\.yaml' is a named pipe \(FIFO\), expected a scene file"),
    (["perceive", "{d}/clouds", "--truth", "{p}"], r"--truth: is a named pipe \(FIFO\)"),
])
def test_a_fifo_given_as_an_input_is_named_for_what_it_is(tmp_path, capsys, argv, message):
    """Every command refuses a named pipe from its ``stat`` (opening it would block), saying
    what it is: exit 2, one line."""
    from secplan.cli.main import main

    fifo = tmp_path / "p.yaml"
    os.mkfifo(fifo)
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "a.csv").write_text("1,2,3\n4,5,6\n7,8,9\n")
    (tmp_path / "suite").mkdir()
    (tmp_path / "suite" / "suite.yaml").write_text("problems:\n  - {scene: p.yaml, goal: 'on(a, b)'}\n")
    os.mkfifo(tmp_path / "suite" / "p.yaml")
    (tmp_path / "clouds").mkdir()
    args = [a.format(p=fifo, d=tmp_path) for a in argv]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("secplan: error: "), err
    assert __import__("re").search(message, err[0]), err[0]


def test_why_not_names_what_is_there(tmp_path):
    assert str(readers.why_not(tmp_path / "none", "a file")).endswith(": no such file")
    assert "is a device, expected a file (only regular files are read)" in str(
        readers.why_not("/dev/zero", "a file"))
    (tmp_path / "f").write_text("x")
    assert str(readers.why_not(tmp_path / "f", "a folder of images")).endswith(
        "is a file, expected a folder of images")
    os.symlink(tmp_path / "gone", tmp_path / "dangling")
    assert str(readers.why_not(tmp_path / "dangling", "a file", missing="no such file or folder")
               ).endswith(": no such file or folder")


def test_the_limit_option_sets_the_limit_for_one_command(tmp_path, capsys, monkeypatch):
    """``--limit KIND=SIZE`` is the variable for one command: it wins over the variable,
    raises a limit as well as lowers it, and leaves the environment as it was."""
    from secplan.cli.main import main

    scene = tmp_path / "s.yaml"
    scene.write_text("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\n")
    monkeypatch.setenv("SECPLAN_MAX_YAML_BYTES", "10")
    assert main(["scene", "check", str(scene)]) == 2
    assert "set SECPLAN_MAX_YAML_BYTES to raise it, or pass --limit yaml=SIZE" in capsys.readouterr().err
    assert main(["--limit", "yaml=1K", "scene", "check", str(scene)]) == 0
    assert os.environ["SECPLAN_MAX_YAML_BYTES"] == "10"
    monkeypatch.delenv("SECPLAN_MAX_YAML_BYTES")
    assert main(["--limit", "yaml=10", "scene", "check", str(scene)]) == 2
    assert "SECPLAN_MAX_YAML_BYTES" not in os.environ


@pytest.mark.parametrize("text, expected", [
    ("yaml=10MiB", ("yaml", 10 << 20)), ("pixels=100M", ("image", 100_000_000)),
    ("points=2k", ("cloud", 2000)), ("results=1G", ("results", 1 << 30)), ("text=500", ("text", 500)),
])
def test_parse_limit(text, expected):
    assert readers.parse_limit(text) == expected
