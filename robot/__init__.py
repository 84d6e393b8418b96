"""Robot execution: the action-perception loop of thesis Fig. 3.11 over pluggable backends.

* :mod:`.backend` - the protocol a cell (simulated or real arm) implements;
* :mod:`.kinematic` - fast cell without physics (objects attached when grasped);
* :mod:`.primitives` - plan step -> bound movement primitives (layer 3);
* :mod:`.loop` - perceive, plan, execute, match the observed SEC, replan;
* :mod:`.sim` - the pybullet cell (KUKA iiwa, RGB-D cameras -> geometry perception);
* :mod:`.ik`, :mod:`.trajectory`, :mod:`.dmp` - IK with joint limits, ruckig motions, DMPs;
* :mod:`.faults` - fault injection; :mod:`.layout` - boxes for a scene; :mod:`.cli` - ``secplan run``.

Importing this package is cheap; backends load on first use.
"""

from __future__ import annotations

import lazy_loader

# The backends load on first attribute access (lazy_loader, as scikit-image does), so the CLI
# and the plugin lookup can import this package without pybullet or numpy.
__getattr__, __dir__, _ = lazy_loader.attach(__name__, submod_attrs={
    "backend": ["Backend"],
    "kinematic": ["KinematicCell"],
    "loop": ["run_loop"],
    "primitives": ["compile_step"],
    "sim": ["SimCell"],
})

__all__ = ["Backend", "KinematicCell", "SimCell", "compile_step", "kinematic_cell", "run_loop",
           "sim_cell"]


def kinematic_cell(scene):
    """Entry point ``kinematic`` (``secplan.robot:kinematic_cell``): a kinematic cell for ``scene``.

    (Not named ``kinematic``: that name is the submodule once it has been imported.)
    """
    from .kinematic import KinematicCell

    return KinematicCell(scene)


def sim_cell(scene):
    """Entry point ``sim`` (``secplan.robot:sim_cell``): the pybullet cell for ``scene``."""
    from .sim import SimCell

    return SimCell(scene)
