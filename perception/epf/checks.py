"""Checks of the EPF's arguments: the data, the channel axis, the subwindow sizes, numbers.

One place for the validation that :func:`secplan.perception.epf.denoise` and the noise
estimate (:mod:`.noise`) both run at their top, each failure a one-line
:class:`~secplan.errors.InputError` naming the argument (scikit-image's style). Kept apart
from :mod:`.filter` so that :mod:`.noise` needs nothing of the filter (no import cycle).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence

import numpy as np

from secplan.errors import InputError


def check_data(x) -> np.ndarray:
    """``x`` as an array of real numbers with at least one axis, no NaN, no infinity."""
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:
        raise InputError(f"x: cannot be read as an array ({exc})") from None
    if arr.dtype == bool or not (
        np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)
    ):
        raise InputError(f"x: needs real numbers (integer or float), got dtype {arr.dtype}")
    if arr.ndim == 0:
        raise InputError("x: is a single number; the filter needs at least one axis")
    if arr.size == 0:
        raise InputError(f"x: is empty (shape {arr.shape})")
    if np.issubdtype(arr.dtype, np.floating):
        finite = np.isfinite(arr)
        if not finite.all():
            where = tuple(int(i) for i in np.argwhere(~finite)[0])
            raise InputError(
                f"x: holds NaN or infinity (first at index {where if arr.ndim > 1 else where[0]})"
            )
    return arr


def check_channel_axis(channel_axis, ndim: int) -> int | None:
    """``channel_axis`` as a non-negative axis of an ``ndim``-D array (or ``None``)."""
    if channel_axis is None:
        return None
    if isinstance(channel_axis, (bool, np.bool_)) or not isinstance(channel_axis, numbers.Integral):
        raise InputError(f"channel_axis: must be an integer or None, got {channel_axis!r}")
    if not -ndim <= channel_axis < ndim:
        raise InputError(f"channel_axis: {channel_axis} is out of range for a {ndim}-D array")
    if ndim == 1:
        raise InputError(
            "channel_axis: a 1-D array has no axis left for the samples once one holds channels"
        )
    return int(channel_axis) % ndim


def normalise_window(
    window, lengths: Sequence[int], axes: Sequence[int] | None = None
) -> tuple[int, ...]:
    """Return one subwindow size per data axis, checked against the data's ``lengths``.

    ``window`` is one int for every axis or one per axis; ``axes`` only names the axes in
    messages (the data's own numbering when a channel axis was taken out).

    >>> normalise_window(10, [480, 640])
    (10, 10)
    >>> normalise_window([11, 1], [1000, 3])
    (11, 1)
    """
    axes = list(range(len(lengths))) if axes is None else list(axes)
    if isinstance(window, (bool, np.bool_)):
        raise InputError(f"window: must be a positive integer or one per axis, got {window!r}")
    if isinstance(window, numbers.Integral):
        sizes = [int(window)] * len(lengths)
    else:
        try:
            sizes_raw = list(window)
        except TypeError:
            raise InputError(
                f"window: must be a positive integer or one per axis, got {window!r}"
            ) from None
        if len(sizes_raw) != len(lengths):
            raise InputError(
                f"window: has {len(sizes_raw)} sizes but the data has {len(lengths)} "
                f"non-channel axes"
            )
        sizes = []
        for value in sizes_raw:
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
                raise InputError(f"window: sizes must be integers, got {value!r}")
            sizes.append(int(value))
    for size, length, ax in zip(sizes, lengths, axes):
        if size < 1:
            raise InputError(f"window: sizes must be at least 1, got {size}")
        if size > length:
            raise InputError(
                f"window: {size} is larger than the data along axis {ax} ({length} samples)"
            )
    return tuple(sizes)


def check_nonnegative(value, name: str) -> float:
    """``value`` (the argument ``name``) as a finite float >= 0."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InputError(f"{name}: must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value < 0:
        raise InputError(f"{name}: must be a finite number >= 0, got {value}")
    return value


def check_smoothing_size(value) -> int:
    """``smoothing_size`` as an odd positive int."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise InputError(f"smoothing_size: must be an odd positive integer, got {value!r}")
    if value < 1 or value % 2 == 0:
        raise InputError(f"smoothing_size: must be an odd positive integer, got {value}")
    return int(value)
