"""Fuzz every loader with mutated valid files: only success or InputError, never another error.

Each test starts from a valid file (a shipped example, the built-in ontology's first action,
the shipped knowledge rules, the thesis plan, a point cloud) and applies a few random edits
(bytes deleted, inserted, replaced, the file truncated, lines duplicated or swapped, YAML
tokens or numbers dropped in). Whatever comes out must load, or fail with
:class:`~secplan.errors.InputError` whose message is one line naming the file.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from secplan.errors import InputError
from overlay_data import SLIDE_UNDER  # type: ignore[import-not-found]

REPO = Path(__file__).resolve().parents[2]
#: examples per loader; SECPLAN_FUZZ_EXAMPLES=1000 for a longer hunt
SETTINGS = settings(max_examples=int(os.environ.get("SECPLAN_FUZZ_EXAMPLES", "60")), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
TOKENS = [b":", b"- ", b"&a ", b"*a", b"[", b"]", b"{", b"}", b"\t", b"\n", b"!!str ", b"yes",
          b"~", b"1e999", b"'", b'"', b"-1", b"999999999999", b"nan", b",", b"#", b"\x00", b"\xff"]


@st.composite
def mutated(draw, data: bytes) -> bytes:
    """``data`` after one to four random edits."""
    b = bytearray(data)
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["delete", "insert", "replace", "truncate", "duplicate",
                                   "swap", "token"]))
        n = len(b)
        i = draw(st.integers(0, max(n - 1, 0)))
        if op == "delete" and n:
            del b[i:i + draw(st.integers(1, 16))]
        elif op == "insert":
            b[i:i] = draw(st.binary(min_size=1, max_size=8))
        elif op == "replace" and n:
            b[i] = draw(st.integers(0, 255))
        elif op == "truncate":
            del b[i:]
        elif op == "token":
            b[i:i] = draw(st.sampled_from(TOKENS))
        else:
            lines = bytes(b).split(b"\n")
            if len(lines) > 1:
                j = draw(st.integers(0, len(lines) - 1))
                k = draw(st.integers(0, len(lines) - 1))
                if op == "duplicate":
                    lines.insert(k, lines[j])
                else:
                    lines[j], lines[k] = lines[k], lines[j]
                b = bytearray(b"\n".join(lines))
    return bytes(b)


def _check(exc: InputError, path: Path) -> None:
    text = str(exc)
    assert "\n" not in text, text
    assert path.name in text or text.startswith(("goal", "plan step", "an ontology", "actions")), text


def _write(data: bytes, suffix: str) -> Path:
    d = Path(tempfile.mkdtemp(prefix="secplan-fuzz-"))
    p = d / f"input{suffix}"
    p.write_bytes(data)
    return p


SCENE = (REPO / "examples" / "board_onto_plate.yaml").read_bytes()


@SETTINGS
@given(mutated(SCENE))
def test_scene_yaml(data: bytes) -> None:
    from secplan.sec.ontology import load_ontology
    from secplan.sec.scene import load_scene

    p = _write(data, ".yaml")
    try:
        scene = load_scene(p)
        if scene.goal:  # a scene that loads must also give a goal that parses or fails cleanly
            from secplan.sec.goal import parse_goal_spec

            parse_goal_spec(scene.goal, load_ontology(), scene.names)
    except InputError as exc:
        _check(exc, p)


ONTOLOGY = b"""actions:
  - id: push
    structure_pre: {main: [yes, yes, no]}
    sec:
      hand-main: N T N
      main-main_support: T T T
""" + SLIDE_UNDER.encode()


@SETTINGS
@given(mutated(ONTOLOGY))
def test_ontology_yaml(data: bytes) -> None:
    from secplan.sec.lint import lint_files
    from secplan.sec.ontology import load_ontology

    p = _write(data, ".yaml")
    try:
        load_ontology([p])
    except InputError as exc:
        _check(exc, p)
    try:
        report = lint_files([str(p)])
        for prob in report["files"][0]["problems"]:
            assert "\n" not in prob["message"] and prob["where"].startswith(str(p))
    except InputError as exc:
        _check(exc, p)


KNOWLEDGE = (REPO / "ontology" / "knowledge.yaml").read_bytes()


@SETTINGS
@given(mutated(KNOWLEDGE))
def test_knowledge_yaml(data: bytes) -> None:
    from secplan.sec.knowledge import load_knowledge

    p = _write(data, ".yaml")
    try:
        load_knowledge(p)
    except InputError as exc:
        _check(exc, p)


PLAN = b"(put_on_top red_apple table)\n(put_on_top green_apple table)\n(goal-put_on_top cutting_board plate)\n"


@SETTINGS
@given(mutated(PLAN))
def test_plan_file(data: bytes) -> None:
    from secplan.pddl.validate import read_plan_file, simulate_plan
    from secplan.sec.ontology import load_ontology
    from secplan.sec.scene import load_scene

    p = _write(data, ".plan")
    scene = load_scene(REPO / "examples" / "board_onto_plate.yaml")
    try:
        steps = read_plan_file(p)
        v = simulate_plan(scene, scene.goal, load_ontology(), steps)
        if v.valid:  # a plan of the exported problem ends with its exact target step
            assert steps[-1] == ("goal-put_on_top", "cutting_board", "plate"), steps
            assert all(not s[0].startswith("goal-") for s in steps[:-1]), steps
        elif steps == [tuple(s.strip("()").split()) for s in PLAN.decode().split("\n") if s]:
            pytest.fail(f"the thesis plan was refused: {v.message()}")
    except InputError as exc:
        _check(exc, p)


def _ply() -> bytes:
    pts = np.random.default_rng(0).random((40, 3)).astype("<f4")
    head = (b"ply\nformat binary_little_endian 1.0\nelement vertex 40\nproperty float x\n"
            b"property float y\nproperty float z\nend_header\n")
    return head + pts.tobytes()


def _ply_ascii() -> bytes:
    pts = np.random.default_rng(1).random((20, 3))
    head = (b"ply\nformat ascii 1.0\nelement vertex 20\nproperty float x\nproperty float y\n"
            b"property float z\nend_header\n")
    return head + "".join(f"{x:.5f} {y:.5f} {z:.5f}\n" for x, y, z in pts).encode()


def _pcd(kind: str) -> bytes:
    pts = np.random.default_rng(2).random((20, 3))
    head = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
            f"WIDTH 20\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 20\nDATA {kind}\n").encode()
    if kind == "ascii":
        return head + "".join(f"{x:.5f} {y:.5f} {z:.5f}\n" for x, y, z in pts).encode()
    return head + pts.astype("<f4").tobytes()


def _read_cloud_checked(data: bytes, suffix: str) -> None:
    pytest.importorskip("open3d")
    from secplan.geometry.pointcloud_io import read_cloud

    p = _write(data, suffix)
    try:
        pts = read_cloud(p)
        assert pts.ndim == 2 and pts.shape[1] == 3 and np.isfinite(pts).all()
    except InputError as exc:
        _check(exc, p)


@SETTINGS
@given(st.one_of(mutated(_ply()), mutated(_ply_ascii())))
def test_ply(data: bytes) -> None:
    _read_cloud_checked(data, ".ply")


@SETTINGS
@given(st.one_of(mutated(_pcd("ascii")), mutated(_pcd("binary"))))
def test_pcd(data: bytes) -> None:
    _read_cloud_checked(data, ".pcd")


def test_a_cut_binary_ply_is_refused_not_read_short() -> None:
    """The mutation the fuzzers rely on catching: half a binary file is an error."""
    pytest.importorskip("open3d")
    from secplan.geometry.pointcloud_io import read_cloud

    data = _ply()
    p = _write(data[: len(data) - 200], ".ply")
    with pytest.raises(InputError, match="truncated"):
        read_cloud(p)


def _npz(compressed: bool) -> bytes:
    import io

    rng = np.random.default_rng(3)
    points = rng.random((30, 3))
    labels = np.repeat(np.arange(3), 10)
    buf = io.BytesIO()
    (np.savez_compressed if compressed else np.savez)(buf, points=points, labels=labels,
                                                      names=np.array(["cup", "plate", "box"]))
    return buf.getvalue()


#: a mutated array file must be judged within this time and allocate at most this much
NPY_SECONDS = 5.0
NPY_PEAK_BYTES = 200 * 1024 * 1024


def _bounded(read, p: Path) -> None:
    """``read(p)`` loads clean clouds or raises one InputError naming ``p`` (exit 2), within
    :data:`NPY_SECONDS` and :data:`NPY_PEAK_BYTES` (numpy reports its buffers to
    tracemalloc), writing nothing beside ``p``."""
    import time
    import tracemalloc

    before = sorted(p.parent.iterdir())
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        for name, pts in read(p).items():
            assert pts.ndim == 2 and pts.shape[1] == 3 and np.isfinite(pts).all(), name
    except InputError as exc:
        _check(exc, p)
        assert exc.exit_code == 2
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert time.perf_counter() - t0 < NPY_SECONDS
    assert peak < NPY_PEAK_BYTES, f"{peak / 2**20:.0f} MiB"
    assert sorted(p.parent.iterdir()) == before


@SETTINGS
@given(st.one_of(mutated(_npz(False)), mutated(_npz(True))))
def test_npz(data: bytes) -> None:
    """Labelled ``.npz`` clouds (``secplan perceive scene.npz``), stored and compressed."""
    from secplan.geometry.pointcloud_io import read_labelled

    _bounded(read_labelled, _write(data, ".npz"))


def _npy() -> bytes:
    import io

    buf = io.BytesIO()
    np.save(buf, np.random.default_rng(4).random((25, 3)))
    return buf.getvalue()


@SETTINGS
@given(mutated(_npy()))
def test_npy(data: bytes) -> None:
    """One object's ``.npy`` cloud (``geometry directions A.npy B.npy``, ``perceive DIR``)."""
    from secplan.geometry.pointcloud_io import read_cloud

    _bounded(lambda p: {"cloud": read_cloud(p)}, _write(data, ".npy"))


def test_a_huge_npy_header_is_refused_not_allocated() -> None:
    """The header of a 25-point file claiming 10^9 points: refused before any allocation."""
    from secplan.geometry.pointcloud_io import read_cloud

    data = _npy()
    head_end = data.index(b"\n") + 1
    head = data[:head_end].replace(b"(25, 3), ", b"(999999999, 3), ")
    head = head[:-8] + b"\n"  # keep the header's length (its padding shrinks)
    p = _write(head + data[head_end:], ".npy")
    import tracemalloc

    tracemalloc.start()
    try:
        with pytest.raises(InputError, match=r"promises 23999999976 bytes"):
            read_cloud(p)
        assert tracemalloc.get_traced_memory()[1] < 1024 * 1024
    finally:
        tracemalloc.stop()
