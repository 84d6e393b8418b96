"""Robot execution: the action-perception loop of thesis Fig. 3.11 over pluggable backends.

* :mod:`.backend` - the protocol a cell (simulated or real arm) implements;
* :mod:`.kinematic` - fast cell without physics (objects attached when grasped);
* :mod:`.primitives` - plan step -> bound movement primitives (layer 3);
* :mod:`.loop` - perceive, plan, execute, match the observed SEC, replan;
* :mod:`.faults` - fault injection; :mod:`.layout` - boxes for a scene; :mod:`.cli` - ``secplan run``.

Importing this package is cheap; backends load on first use.
"""

from __future__ import annotations

import importlib

_LAZY = {"KinematicCell": ("kinematic", "KinematicCell"), "run_loop": ("loop", "run_loop"),
         "Backend": ("backend", "Backend"), "compile_step": ("primitives", "compile_step")}

__all__ = ["Backend", "KinematicCell", "compile_step", "kinematic", "run_loop"]


def __getattr__(name: str):
    if name in _LAZY:
        module, attr = _LAZY[name]
        return getattr(importlib.import_module(f"{__name__}.{module}"), attr)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def kinematic(scene):
    """Entry point ``secplan.robot: kinematic``: a kinematic cell for ``scene``."""
    from .kinematic import KinematicCell

    return KinematicCell(scene)
