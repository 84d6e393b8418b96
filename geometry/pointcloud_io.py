"""Reading, checking and writing the point clouds that perception hands to the geometry.

Accepted inputs:

* ``NAME.ply`` / ``NAME.pcd`` - one object's points (read with open3d);
* ``NAME.npy`` - an ``(N, 3)`` float array;
* ``SCENE.npz`` - one labelled cloud: ``points`` ``(N, 3)`` and ``labels`` ``(N,)``
  (integers or strings), optionally ``names`` (one name per integer label, indexed by the
  label). Points whose label is negative or the empty string are unlabelled background.

Every cloud goes through :func:`validate_points`, which turns the ways a cloud can be
unusable (empty, NaN/inf, one point, all points equal or on one line) into an
:class:`~secplan.errors.InputError` naming the file. Coplanar clouds are *accepted*: a
table top or a plate seen from above is a plane, and the reasoning handles it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from secplan.atomic import write_bytes
from secplan.errors import InputError

CLOUD_SUFFIXES = (".ply", ".pcd", ".npy")
LABELLED_SUFFIXES = (".npz",)
MIN_POINTS = 3


def validate_points(
    points, *, where: str = "points", min_points: int = MIN_POINTS, dedupe: bool = True
) -> np.ndarray:
    """Return ``points`` as a clean ``(N, 3)`` float64 array, or raise :class:`InputError`.

    Exact duplicate points are dropped (they carry no information and break the local
    fits) unless ``dedupe`` is false (a cheaper check for clouds about to be downsampled). What is left must hold at least ``min_points`` distinct points that do not all
    lie on one line.

    >>> validate_points([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]]).shape
    (3, 3)
    """
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"not a numeric array ({exc})", where=where) from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(f"expected an (N, 3) array of points, got shape {arr.shape}", where=where)
    if len(arr) == 0:
        raise InputError("the point cloud is empty", where=where)
    bad = ~np.all(np.isfinite(arr), axis=1)
    if bad.any():
        first = int(np.argmax(bad))
        raise InputError(
            f"{int(bad.sum())} point(s) with NaN or inf coordinates (first at index {first})",
            where=where,
        )
    distinct = np.unique(arr, axis=0) if dedupe or len(arr) < 10 * min_points else arr
    if dedupe:
        arr = distinct
    if len(distinct) < min_points:
        raise InputError(
            f"need at least {min_points} distinct points, got {len(distinct)}", where=where
        )
    centred = arr - arr.mean(axis=0)
    # the squared singular values are the eigenvalues of the 3 x 3 scatter matrix, which
    # is cheap; only when it leaves the answer in doubt (second eigenvalue under 1e-6 of
    # the first, far above its rounding error) is the exact SVD of the whole cloud taken
    ev = np.linalg.eigvalsh(centred.T @ centred)
    if not (ev[2] > 1e-20 and ev[1] > 1e-6 * ev[2]):
        sv = np.linalg.svd(centred, compute_uv=False)
        if sv[0] <= 1e-12 or sv[1] <= 1e-9 * max(sv[0], 1e-12):
            raise InputError("all points lie on one line; a surface is needed", where=where)
    return np.ascontiguousarray(arr)


def box_mask(points: np.ndarray, lo, hi) -> np.ndarray:
    """Which rows of ``points`` lie in the axis-aligned box ``[lo, hi]`` (bounds included).

    Column by column: several times faster than comparing whole ``(N, 3)`` arrays.
    """
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    return ((x >= lo[0]) & (x <= hi[0]) & (y >= lo[1]) & (y <= hi[1])
            & (z >= lo[2]) & (z <= hi[2]))


def read_cloud(path: str | os.PathLike[str]) -> np.ndarray:
    """Read one object's cloud (``.ply``, ``.pcd`` or ``.npy``) and validate it."""
    p = Path(path)
    where = str(p)
    suffix = p.suffix.lower()
    if suffix not in CLOUD_SUFFIXES:
        raise InputError(
            f"unknown point cloud type {p.suffix or '(none)'!r}; expected one of "
            f"{', '.join(CLOUD_SUFFIXES)}",
            where=where,
        )
    if not p.is_file():
        raise InputError("no such file", where=where)
    if suffix == ".npy":
        try:
            data = np.load(p, allow_pickle=False)
        except (ValueError, OSError) as exc:
            raise InputError(f"cannot read as .npy ({exc})", where=where) from None
        return validate_points(data, where=where)
    import open3d as o3d

    if p.stat().st_size == 0:
        raise InputError("the file is empty", where=where)
    with _quiet_open3d(o3d):
        pcd = o3d.io.read_point_cloud(str(p), format="auto")
    pts = np.asarray(pcd.points, dtype=float)
    if len(pts) == 0:
        raise InputError("no points could be read (corrupt file or no vertices)", where=where)
    return validate_points(pts, where=where)


def read_labelled(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read a labelled ``.npz`` cloud; return ``{name: points}`` (background under ``""``).

    Objects are named by ``names[label]`` when ``names`` is present, by the label itself
    when labels are strings, and ``obj<label>`` otherwise.
    """
    p = Path(path)
    where = str(p)
    if p.suffix.lower() not in LABELLED_SUFFIXES:
        raise InputError(f"unknown labelled cloud type {p.suffix!r}; expected .npz", where=where)
    if not p.is_file():
        raise InputError("no such file", where=where)
    try:
        with np.load(p, allow_pickle=False) as data:
            files = set(data.files)
            missing = {"points", "labels"} - files
            if missing:
                raise InputError(
                    f"missing array(s) {', '.join(sorted(missing))} (has {', '.join(sorted(files)) or 'none'})",
                    where=where,
                )
            points = np.asarray(data["points"])
            labels = np.asarray(data["labels"])
            names = np.asarray(data["names"]) if "names" in files else None
    except InputError:
        raise
    except (ValueError, OSError) as exc:
        raise InputError(f"cannot read as .npz ({exc})", where=where) from None
    if points.ndim != 2 or points.shape[1] != 3:
        raise InputError(f"points: expected shape (N, 3), got {points.shape}", where=where)
    if labels.ndim != 1 or len(labels) != len(points):
        raise InputError(
            f"labels: expected one label per point ({len(points)}), got shape {labels.shape}",
            where=where,
        )
    groups: dict[str, np.ndarray] = {}
    if labels.dtype.kind in "US":
        keys = labels.astype(str)
        for name in np.unique(keys):
            groups[str(name)] = points[keys == name]
    elif labels.dtype.kind in "iu":
        for lab in np.unique(labels):
            lab = int(lab)
            if lab < 0:
                name = ""
            elif names is not None:
                if lab >= len(names):
                    raise InputError(
                        f"labels: label {lab} has no entry in names (length {len(names)})",
                        where=where,
                    )
                name = str(names[lab])
            else:
                name = f"obj{lab}"
            groups[name] = np.concatenate([groups[name], points[labels == lab]]) if name in groups else points[labels == lab]
    else:
        raise InputError(f"labels: expected integers or strings, got dtype {labels.dtype}", where=where)
    out: dict[str, np.ndarray] = {}
    for name, pts in groups.items():
        label_where = f"{where}: label {name!r}" if name else f"{where}: background"
        out[name] = validate_points(pts, where=label_where)
    return out


def write_ply(path: str | os.PathLike[str], points: np.ndarray) -> None:
    """Write ``points`` as a binary little-endian PLY file, atomically."""
    pts = np.ascontiguousarray(np.asarray(points, dtype="<f4").reshape(-1, 3))
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(pts)}\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n"
    ).encode("ascii")
    write_bytes(path, header + pts.tobytes())


class _quiet_open3d:
    """Silence open3d's own warnings while reading (we report problems ourselves)."""

    def __init__(self, o3d) -> None:
        self._o3d = o3d

    def __enter__(self):
        u = self._o3d.utility
        u.set_verbosity_level(u.VerbosityLevel.Error)
        return self

    def __exit__(self, *exc) -> None:
        u = self._o3d.utility
        u.set_verbosity_level(u.VerbosityLevel.Warning)


def voxel_downsample(points: np.ndarray, voxel: float) -> np.ndarray:
    """Average the points in each cube of side ``voxel`` metres (open3d); 0 keeps all."""
    if voxel is None or voxel == 0:
        return points
    if not (np.isfinite(voxel) and voxel > 0):
        raise InputError(f"voxel: must be a non-negative number of metres, got {voxel}")
    import open3d as o3d

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(points, dtype=float)))
    return np.asarray(pcd.voxel_down_sample(float(voxel)).points)
