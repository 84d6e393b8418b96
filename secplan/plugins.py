"""Plugins: the entry-point groups through which secplan finds code it does not ship.

A distribution (secplan itself, or any third-party package) declares objects under four
groups of ``importlib.metadata`` entry points, and secplan looks them up by name at run
time - nothing is hard-coded, so installing a package is all it takes to add a backend:

``secplan.cli``
    ``register(subparsers, common)`` callables that add sub-commands (read by
    :mod:`secplan.cli.main`).
``secplan.robot``
    Robot backends: a callable ``factory(scene) -> Backend`` (the protocol of
    :mod:`secplan.robot.backend`). ``secplan run --backend NAME`` accepts every name
    registered here, and its help lists them. secplan registers ``kinematic`` and ``sim``.
``secplan.perception``
    Perception plugins: an object with ``name``, ``summary`` and the callables it names in
    ``calls`` (the protocol :class:`secplan.perception.plugin.PerceptionPlugin`), such as
    ``evo`` (:data:`secplan.perception.evo.plugin`), ``epf`` (the denoising filter,
    :data:`secplan.perception.epf.plugin`) and ``geometry`` (:data:`secplan.geometry.plugin`).
``secplan.layer``
    Planning layers above the SEC search for ``secplan plan --layer NAME``: a callable
    ``plan_layer(scene, goal, ontology, *, knowledge, planner, **limits)`` returning a result
    with ``sec`` (the SEC planner's :class:`~secplan.sec.search.SearchResult`, ``None`` when
    the layer found no plan), ``symbolic`` (the layer's own plan) and ``to_json()``. The pddl
    plugin registers ``symbolic`` (:func:`secplan.pddl.symbolic.plan_symbolic`, thesis
    Fig. 3.22); the core's own layer, ``merged``, needs no entry point. So the core CLI
    reaches the pddl plugin only through this group, never by an import (docs/architecture.md,
    the import contracts).

A third-party package declares, in its ``pyproject.toml``::

    [project.entry-points."secplan.robot"]
    mine = "my_package.cell:make_cell"

Listing names reads only the installed distributions' metadata (cheap: nothing is
imported); :func:`load` imports the one object asked for. Two distributions that register
the same name: the first found on ``sys.path`` wins (as ``importlib.metadata`` orders them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from secplan.errors import InputError, suggest

if TYPE_CHECKING:
    from importlib import metadata

CLI = "secplan.cli"
ROBOT = "secplan.robot"
PERCEPTION = "secplan.perception"
LAYER = "secplan.layer"


def entry_points(group: str) -> dict[str, metadata.EntryPoint]:
    """The entry points registered in ``group``, by name (sorted; first one per name)."""
    from importlib import metadata  # 20-30 ms to import: only where a plugin is looked up

    out: dict[str, metadata.EntryPoint] = {}
    for ep in metadata.entry_points(group=group):
        out.setdefault(ep.name, ep)
    return dict(sorted(out.items()))


def names(group: str) -> list[str]:
    """The names registered in ``group``, sorted (imports nothing)."""
    return list(entry_points(group))


def check_name(group: str, name: str, *, what: str, flag: str) -> None:
    """Raise :class:`InputError` (``FLAG: unknown WHAT 'x' (did you mean 'y'?); ...``)
    unless ``name`` is registered in ``group``."""
    known = names(group)
    if name not in known:
        listed = ", ".join(known) if known else "none installed"
        raise InputError(f"{flag}: unknown {what} {name!r}{suggest(name, known)}; "
                         f"registered: {listed}")


def load(group: str, name: str, *, what: str = "plugin", flag: str | None = None):
    """Import and return the object registered as ``name`` in ``group``.

    An unknown name is bad input (:class:`InputError` naming ``flag`` or the group, with a
    did-you-mean hint and the registered names); an entry point that cannot be imported
    raises its ``ImportError`` (the CLI names the missing extra).
    """
    check_name(group, name, what=what, flag=flag or group)
    return entry_points(group)[name].load()


def robot_backend(name: str, *, flag: str = "--backend"):
    """The factory ``factory(scene) -> Backend`` registered as ``name`` in ``secplan.robot``."""
    return load(ROBOT, name, what="backend", flag=flag)


def perception_plugin(name: str, *, flag: str = "perception"):
    """The object registered as ``name`` in ``secplan.perception``."""
    return load(PERCEPTION, name, what="perception plugin", flag=flag)


def planning_layer(name: str, *, flag: str = "--layer"):
    """The callable ``plan_layer(scene, goal, ontology, ...)`` registered as ``name`` in
    ``secplan.layer`` (the group's entry in the module docstring)."""
    return load(LAYER, name, what="planning layer", flag=flag)
