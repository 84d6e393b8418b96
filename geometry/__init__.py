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

from types import SimpleNamespace

import lazy_loader

# Submodules load on first attribute access (lazy_loader, as scikit-image does), so the CLI
# and the planner can import this package without open3d.
__getattr__, __dir__, _ = lazy_loader.attach(__name__, submod_attrs={
    "reasoning": ["blocked_directions", "prepare_cloud", "PairDirections"],
    "relations": ["perceive", "dump_scene"],
    "pointcloud_io": ["read_cloud", "read_labelled"],
    "cones": ["BlockedCone"],
})

__all__ = [
    "BlockedCone", "PairDirections", "blocked_directions", "dump_scene", "perceive",
    "plugin", "prepare_cloud", "read_cloud", "read_labelled",
]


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


#: What the core finds under the ``secplan.perception`` entry point ``geometry``
#: (the protocol :class:`secplan.perception.plugin.PerceptionPlugin`).
plugin = SimpleNamespace(
    name="geometry",
    summary="labelled point clouds -> scene (on/beside relations, ESEC free directions)",
    calls=("blocked_directions", "perceive", "perceive_directory"),
    blocked_directions=_blocked_directions,
    perceive=_perceive,
    perceive_directory=_perceive_dir,
)
