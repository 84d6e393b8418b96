"""Reading and checking an EVO data set folder (the layout :mod:`.synthetic` writes).

Every problem a user can cause is an :class:`~secplan.errors.InputError` naming the file,
line or field: a missing folder or file, a malformed line, IMU time stamps that do not
increase. Frames that are listed in ``times.txt`` but missing or unreadable are *not* an
error: :func:`iter_frames` yields ``None`` for them and the pipeline flags those frames as
degraded (the IMU carries the pose across the gap). Only when no frame can be read at all is
the data set refused.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from secplan import readers
from secplan.errors import InputError

from .camera import HyperbolicCamera
from .so3 import quat_to_matrix

__all__ = ["Dataset", "iter_frames", "load_dataset", "read_table", "read_tum"]


@dataclass
class Dataset:
    """A loaded data set: camera, frame list, IMU and the initial state."""

    root: Path
    camera: HyperbolicCamera
    frame_index: np.ndarray
    frame_times: np.ndarray
    imu: dict[str, np.ndarray] | None
    initial_rotation: np.ndarray
    initial_position: np.ndarray
    initial_velocity: np.ndarray
    meta: dict

    def image_path(self, k: int) -> Path:
        return self.root / "images" / f"{int(self.frame_index[k]):06d}.png"


def read_table(path: Path, columns: int, name: str) -> np.ndarray:
    """Whitespace-separated numbers, ``#`` comments allowed; errors name ``file:line``."""
    if not path.is_file():
        raise readers.why_not(path, f"a {name} table", missing="file not found")
    rows = []
    text = readers.read_text(path, "text", what=f"a {name} table")
    for ln, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.replace(",", " ").split()
        if len(parts) != columns:
            raise InputError(f"{path}:{ln}: expected {columns} numbers per line, got {len(parts)}")
        try:
            vals = [float(x) for x in parts]
        except ValueError:
            raise InputError(f"{path}:{ln}: not a number in {line!r}") from None
        if not all(np.isfinite(vals)):
            raise InputError(f"{path}:{ln}: NaN or infinite value")
        rows.append(vals)
    if not rows:
        raise InputError(f"{path}: no {name} rows")
    return np.asarray(rows, dtype=np.float64)


def _increasing(t: np.ndarray, path: Path, what: str) -> None:
    bad = np.flatnonzero(np.diff(t) <= 0)
    if len(bad):
        raise InputError(f"{path}: {what} time stamps out of order at row {bad[0] + 2} ({t[bad[0]]:.6f} then {t[bad[0] + 1]:.6f})")


def read_tum(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A TUM trajectory file: times (n,), positions (n, 3), rotations (n, 3, 3)."""
    p = Path(path)
    data = read_table(p, 8, "trajectory")
    _increasing(data[:, 0], p, "trajectory")
    q = data[:, 4:8]
    if np.any(np.linalg.norm(q, axis=1) < 1e-9):
        raise InputError(f"{p}: a quaternion has zero length")
    return data[:, 0], data[:, 1:4], quat_to_matrix(q)


def load_dataset(root: str | Path, *, need_imu: bool = True) -> Dataset:
    """Check and load the folder ``root``; see the module docstring for what is an error."""
    import yaml

    d = Path(root)
    if not d.is_dir():
        raise readers.why_not(d, "a data set folder", missing="data set folder not found")
    cam_file = d / "camera.yaml"
    if not cam_file.is_file():
        raise readers.why_not(cam_file, "a camera YAML file",
                              missing=f"file not found (is {d} an 'evo render' folder?)")
    try:
        meta = yaml.safe_load(readers.read_text(cam_file, "yaml", what="a camera YAML file"))
    except yaml.YAMLError as exc:
        raise InputError(f"{cam_file}: not valid YAML: {str(exc).splitlines()[0]}") from None
    if not isinstance(meta, dict):
        raise InputError(f"{cam_file}: expected a mapping")
    camera = HyperbolicCamera.from_dict(meta.get("camera"), where=f"{cam_file}: camera")
    times = read_table(d / "times.txt", 2, "frame")
    _increasing(times[:, 1], d / "times.txt", "frame")
    if not (d / "images").is_dir():
        raise readers.why_not(d / "images", "a folder of images", missing="folder not found")
    imu = None
    imu_file = d / "imu.txt"
    if need_imu or imu_file.exists():
        data = read_table(imu_file, 7, "IMU")
        _increasing(data[:, 0], imu_file, "IMU")
        imu = {"t": data[:, 0], "acc": data[:, 1:4], "gyro": data[:, 4:7]}
    def vec(name: str, n: int, default) -> np.ndarray:
        v = meta.get(name, default)
        try:
            arr = np.asarray(v, dtype=np.float64).reshape(n)
        except (TypeError, ValueError):
            raise InputError(f"{cam_file}: {name}: expected {n} numbers") from None
        return arr

    q0 = vec("initial_quaternion", 4, [0, 0, 0, 1])
    if np.linalg.norm(q0) < 1e-9:
        raise InputError(f"{cam_file}: initial_quaternion has zero length")
    return Dataset(
        d,
        camera,
        times[:, 0].astype(np.int64),
        times[:, 1],
        imu,
        quat_to_matrix(q0),
        vec("initial_position", 3, [0, 0, 0]),
        vec("initial_velocity", 3, [0, 0, 0]),
        meta,
    )


def iter_frames(ds: Dataset) -> Iterator[tuple[int, float, np.ndarray | None, str]]:
    """``(k, t, image or None, problem)`` for every listed frame; never raises for a frame
    (an image above the ``image`` pixel limit, by its header, is a problem, not decoded)."""
    readers.quiet_opencv()
    import cv2

    for k, t in enumerate(ds.frame_times):
        path = ds.image_path(k)
        if not path.is_file():
            yield k, float(t), None, f"missing frame {path.name}"
            continue
        try:
            raw = np.frombuffer(readers.read_image_bytes(path), dtype=np.uint8)
        except InputError as exc:
            yield k, float(t), None, str(exc).removeprefix(f"{path}: ").split(" (set ")[0]
            continue
        img = cv2.imdecode(raw, cv2.IMREAD_GRAYSCALE) if raw.size else None
        if img is None:
            yield k, float(t), None, f"unreadable image {path.name}"
        elif img.shape != (ds.camera.height, ds.camera.width):
            yield k, float(t), None, f"{path.name} is {img.shape[1]}x{img.shape[0]} px, camera is {ds.camera.width}x{ds.camera.height}"
        else:
            yield k, float(t), img, ""
