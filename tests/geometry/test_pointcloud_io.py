"""Reading and checking point clouds: every bad input is a one-line InputError."""

import numpy as np
import pytest
from secplan.geometry.pointcloud_io import read_cloud, read_labelled, validate_points, write_ply

from secplan.errors import InputError

SQUARE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)


@pytest.mark.parametrize(
    "points, message",
    [
        (np.zeros((0, 3)), "empty"),
        ([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], "NaN or inf"),
        ([[0, 0, np.inf], [1, 0, 0], [0, 1, 0]], "NaN or inf"),
        ([[0.1, 0.2, 0.3]], "at least 3 distinct"),
        ([[1, 1, 1]] * 50, "at least 3 distinct"),
        ([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]], "one line"),
        (np.zeros((5, 2)), "shape"),
        ([["a", "b", "c"]], "numeric"),
    ],
)
def test_bad_point_arrays(points, message):
    with pytest.raises(InputError, match=message) as err:
        validate_points(points, where="cup.ply")
    assert str(err.value).startswith("cup.ply: ") and "\n" not in str(err.value)


def test_coplanar_clouds_are_accepted_and_duplicates_dropped():
    pts = np.vstack([SQUARE, SQUARE])
    assert validate_points(pts).shape == (4, 3)


def test_ply_round_trip(tmp_path):
    pts = np.random.default_rng(0).random((100, 3))
    write_ply(tmp_path / "box.ply", pts)
    back = read_cloud(tmp_path / "box.ply")
    assert back.shape == (100, 3)
    assert np.allclose(np.sort(back, axis=0), np.sort(pts.astype(np.float32), axis=0))


def test_unknown_type_missing_and_corrupt_files(tmp_path):
    (tmp_path / "cup.xyz").write_text("0 0 0\n")
    with pytest.raises(InputError, match="unknown point cloud type '.xyz'"):
        read_cloud(tmp_path / "cup.xyz")
    with pytest.raises(InputError, match="no such file"):
        read_cloud(tmp_path / "nothing.ply")
    (tmp_path / "empty.ply").write_bytes(b"")
    with pytest.raises(InputError, match="empty"):
        read_cloud(tmp_path / "empty.ply")
    (tmp_path / "junk.ply").write_bytes(b"this is not a ply file at all")
    with pytest.raises(InputError, match="not a PLY file"):
        read_cloud(tmp_path / "junk.ply")


def test_labelled_npz(tmp_path):
    pts = np.vstack([SQUARE, SQUARE + [0, 0, 1], SQUARE + [5, 5, 5]])
    labels = np.repeat([0, 1, -1], 4)
    np.savez(tmp_path / "s.npz", points=pts, labels=labels, names=np.array(["cup", "box"]))
    groups = read_labelled(tmp_path / "s.npz")
    assert sorted(groups) == ["", "box", "cup"] and len(groups["box"]) == 4


@pytest.mark.parametrize(
    "arrays, message",
    [
        ({"points": SQUARE, "labels": np.zeros(3, int)}, "one label per point"),
        ({"points": SQUARE}, "missing array"),
        ({"points": SQUARE, "labels": np.array([0, 0, 0, 7]), "names": np.array(["a"])}, "label 7"),
        ({"points": SQUARE, "labels": np.zeros(4)}, "integers or strings"),
    ],
)
def test_bad_labelled_npz(tmp_path, arrays, message):
    np.savez(tmp_path / "bad.npz", **arrays)
    with pytest.raises(InputError, match=message):
        read_labelled(tmp_path / "bad.npz")


# --- ASCII bodies: capped by the declared rows before a row is read -------------------------

def _sparse_ply(path, vertices: int, body_bytes: int) -> None:
    """An ASCII PLY whose header declares ``vertices`` and whose body is ``body_bytes`` of
    (sparse, unwritten) zeros: a file of gigabytes that takes no disk."""
    head = (f"ply\nformat ascii 1.0\nelement vertex {vertices}\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n").encode()
    with open(path, "wb") as fh:
        fh.write(head)
        fh.truncate(len(head) + body_bytes)


@pytest.mark.parametrize("vertices, body, message", [
    (3, 3 << 30, r"the ASCII body holds 3,221,225,472 bytes, more than its 3 rows can take"),
    (10**9, 3 << 30, r"1,000,000,000 points is larger than the limit"),
])
def test_a_huge_ascii_body_or_count_is_refused_unread(tmp_path, vertices, body, message):
    """A small declared count with a 3 GiB body, and a count of 10^9 with a body big enough
    to hold it: both refused from the header and the file's size, reading nothing of the
    body (tracemalloc sees every allocation: far below a single row buffer of the file)."""
    import time
    import tracemalloc

    from secplan.geometry.pointcloud_io import check_cloud_header

    path = tmp_path / "big.ply"
    _sparse_ply(path, vertices, body)
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(InputError, match=message):
            check_cloud_header(path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1 << 20 and time.perf_counter() - t0 < 1.0


def test_an_ascii_body_is_read_a_line_at_a_time(tmp_path):
    """Rows are checked in order, truncation before a garbled row (as before the cap)."""
    from secplan.geometry.pointcloud_io import check_cloud_header

    head = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n")
    ok = tmp_path / "ok.ply"
    ok.write_text(head + "0 0 0\n\n1 0 0\n0 1 0\n0 0 1\n")
    assert check_cloud_header(ok) == 4
    garbled = tmp_path / "garbled.ply"
    garbled.write_text(head + "0 0 0\n1 0\n0 1 0\n0 0 1\n")
    with pytest.raises(InputError, match="row 2 after the header holds 2 values, expected 3"):
        check_cloud_header(garbled)
    both = tmp_path / "both.ply"
    both.write_text(head + "0 0 0\n1 0\n" + " " * 20 + "\n")
    with pytest.raises(InputError, match="truncated: the header promises 4 rows, the file holds 2"):
        check_cloud_header(both)
