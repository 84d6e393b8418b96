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
