"""Ground truth for the EVO tests: where a ray meets the procedural world."""

import numpy as np


def cast_rays(o, d, world):
    """Distance along each ray ``o + t d`` to the first surface of ``world`` (inf: none).

    A reference ray caster in plain numpy (ground, boxes, room) for a few rays: the
    ground truth that tests compare tracked pixels and rendered motion with.
    """
    best = np.where(d[:, 2] < 0, -o[:, 2] / np.where(d[:, 2] < 0, d[:, 2], -1), np.inf)
    for b in world.boxes:
        with np.errstate(divide="ignore", invalid="ignore"):
            t0, t1 = (b[:3] - o) / d, (b[3:] - o) / d
        tn = np.nanmax(np.minimum(t0, t1), axis=1)
        tf = np.nanmin(np.maximum(t0, t1), axis=1)
        hit = (tn < tf) & (tn > 1e-6) & (tn < best)
        best[hit] = tn[hit]
    if world.room is not None:
        with np.errstate(divide="ignore"):
            t = np.where(d > 0, (world.room[3:] - o) / d, (world.room[:3] - o) / d)
        best = np.minimum(best, t.min(axis=1))
    return best
