"""3D geometric reasoning on point clouds and scene relations for Enriched SECs (thesis Sec. 3.2.3).

Plugin of the ``geometry`` extra (open3d, scipy). The front door::

    from secplan.geometry import blocked_directions, perceive
    r = blocked_directions(cup_points, box_points)      # cones + free approach direction
    p = perceive({"table": t, "cup": c, "box": b})       # scene dict with ESEC poses
    text = p.to_yaml()                                   # the core planner's scene format

Modules: :mod:`.reasoning` (blocked/free directions of a pair), :mod:`.cones` (unions of
cones on the sphere), :mod:`.relations` (touching, on/beside, support plane -> scene),
:mod:`.pointcloud_io` (reading and checking clouds), :mod:`.synthetic` (scenes and a
ray-cast depth camera), :mod:`.ground_truth` (exact answers for synthetic scenes),
:mod:`.metrics` (the thesis's strict/relaxed protocol, precision/recall), :mod:`.render`
(PNG pictures). Importing this package is cheap: heavy modules load on first use.
"""

from __future__ import annotations

import importlib
from types import SimpleNamespace

_LAZY = {
    "blocked_directions": ("reasoning", "blocked_directions"),
    "prepare_cloud": ("reasoning", "prepare_cloud"),
    "PairDirections": ("reasoning", "PairDirections"),
    "perceive": ("relations", "perceive"),
    "dump_scene": ("relations", "dump_scene"),
    "read_cloud": ("pointcloud_io", "read_cloud"),
    "read_labelled": ("pointcloud_io", "read_labelled"),
    "BlockedCone": ("cones", "BlockedCone"),
}

__all__ = [
    "BlockedCone", "PairDirections", "blocked_directions", "dump_scene", "perceive",
    "plugin", "prepare_cloud", "read_cloud", "read_labelled",
]


def __getattr__(name: str):
    if name in _LAZY:
        module, attr = _LAZY[name]
        return getattr(importlib.import_module(f"{__name__}.{module}"), attr)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _blocked_directions(*args, **kwargs):
    """See :func:`secplan.geometry.reasoning.blocked_directions`."""
    from .reasoning import blocked_directions

    return blocked_directions(*args, **kwargs)


def _perceive(*args, **kwargs):
    """See :func:`secplan.geometry.relations.perceive`."""
    from .relations import perceive

    return perceive(*args, **kwargs)


def _perceive_dir(*args, **kwargs):
    """See :func:`secplan.geometry.cli.perceive_directory`."""
    from .cli import perceive_directory

    return perceive_directory(*args, **kwargs)


#: What the core finds under the ``secplan.perception`` entry point ``geometry``.
plugin = SimpleNamespace(
    name="geometry",
    blocked_directions=_blocked_directions,
    perceive=_perceive,
    perceive_directory=_perceive_dir,
)
