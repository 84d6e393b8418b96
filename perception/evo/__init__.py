"""Embedded Visual Odometry (EVO) for an omnidirectional camera, fused with an IMU.

The front door of the EVO plugin (thesis Sec. 2.2.3, 2.3.6-2.3.9). Three functions cover
the usual work, and :data:`plugin` bundles them for the ``secplan.perception`` entry point::

    from secplan.perception import evo
    evo.render("line", "/tmp/line", frames=30)          # synthetic data set with ground truth
    result = evo.run("/tmp/line", "/tmp/line/traj.txt")  # EVO + EKF, TUM trajectory out
    evo.evaluate("/tmp/line/traj.txt", "/tmp/line/groundtruth.txt")["ape_rmse"]

Modules behind it, one idea each: :mod:`.camera` (hyperbolic mirror T_H and
Scaramuzza models, dewarping), :mod:`.scenarios` (flights, worlds, IMU),
:mod:`.synthetic` (ray casting), :mod:`.odometry` (features, motion, depth),
:mod:`.ekf` (fusion), :mod:`.pipeline`, :mod:`.baselines`, :mod:`.evaluation`.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import lazy_loader

__all__ = ["SCENARIOS", "evaluate", "plugin", "render", "run"]

# the scenarios need numpy and scipy: they load on first use, so that registering the CLI
# (``secplan --help``) and looking the plugin up import neither (docs/architecture.md,
# "Start-up")
__getattr__, __dir__, _ = lazy_loader.attach(__name__, submod_attrs={"scenarios": ["SCENARIOS"]})


def render(scenario: str, out_dir: str | Path, **kwargs) -> Path:
    """Render scenario ``scenario`` into ``out_dir``; see :func:`.synthetic.render_sequence`."""
    from .synthetic import render_sequence

    return render_sequence(scenario, out_dir, **kwargs)


def run(dataset: str | Path, out: str | Path | None = None, *, use_imu: bool = True, cloud: str | Path | None = None, progress: bool = False, preprocess=None, config=None, map_heading: str = "visual"):
    """Run EVO (+ EKF) on a data set folder; write the TUM trajectory to ``out``.

    ``config`` is an :class:`~secplan.perception.evo.odometry.EvoConfig` (default: the
    benchmark's settings); ``map_heading`` says whose heading the map is built with
    (:data:`~secplan.perception.evo.pipeline.MAP_HEADINGS`).
    """
    from secplan.atomic import write_text

    from .dataset import load_dataset
    from .pipeline import run_evo, tum_text, write_ply

    ds = load_dataset(dataset, need_imu=use_imu)
    result = run_evo(ds, use_imu=use_imu, progress=progress, preprocess=preprocess, config=config, map_heading=map_heading)
    if out is not None:
        write_text(out, tum_text(result.times, result.positions, result.rotations))
    if cloud is not None:
        write_ply(cloud, result.cloud)
    return result


def evaluate(estimate: str | Path, groundtruth: str | Path, **kwargs) -> dict:
    """APE/RPE RMSE, final displacement and path length (metres); see :mod:`.evaluation`."""
    from .evaluation import evaluate as _evaluate

    return _evaluate(estimate, groundtruth, **kwargs)


class _Plugin(SimpleNamespace):
    """The ``secplan.perception`` entry point ``evo``
    (:class:`~secplan.perception.plugin.PerceptionPlugin`): ``render``, ``run``, ``evaluate``
    and ``scenarios`` (the scenario names, loaded on first use)."""

    @property
    def scenarios(self):
        from .scenarios import SCENARIOS

        return SCENARIOS


plugin = _Plugin(name="evo", summary="omnidirectional images (+ IMU) -> camera trajectory "
                 "and map cloud (EVO + EKF)", calls=("render", "run", "evaluate"),
                 render=render, run=run, evaluate=evaluate)
