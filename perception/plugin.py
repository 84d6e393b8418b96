"""The perception plugin protocol: what an entry point of the group ``secplan.perception`` is.

A perception plugin turns sensor data (images, point clouds, recordings) into something the
planner or the loop uses. The robot backends have :class:`secplan.robot.backend.Backend`;
this is the same for perception: a package registers an object under a name,

.. code-block:: toml

    [project.entry-points."secplan.perception"]
    mine = "my_package.perception:plugin"

and :func:`secplan.plugins.perception_plugin` returns it. The object offers three things:

``name: str``
    The name it is registered under (the entry point's name).
``summary: str``
    One line: what it reads and what it gives back.
``calls: tuple[str, ...]``
    The names of the functions it offers as attributes, each a callable: ``epf`` offers
    ``denoise(data, window, tau, ...)``; ``evo`` offers ``render``, ``run`` and
    ``evaluate``; ``geometry`` offers ``blocked_directions``, ``perceive`` and
    ``perceive_directory``. A caller that looks a plugin up by name relies on the calls of
    that name (EVO's ``--epf`` calls ``denoise`` of ``epf``).

Looking a plugin up must stay cheap (``secplan --help`` and the lookup import nothing heavy),
so the calls load their modules on first use. :func:`problems` says what an object lacks;
``tests/perception/test_plugin_protocol.py`` checks every registered entry point with it.
A third-party plugin needs nothing from secplan but this protocol (structural typing: it
need not import it).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable


@runtime_checkable
class PerceptionPlugin(Protocol):
    """What an entry point of ``secplan.perception`` provides; see the module docstring."""

    name: str
    summary: str
    calls: tuple[str, ...]


def problems(obj: object, name: str) -> list[str]:
    """What keeps ``obj``, registered as ``name``, from being a :class:`PerceptionPlugin`
    (empty when nothing does): a missing attribute, a name other than ``name``, a call that
    is not there or not callable."""
    if not isinstance(obj, PerceptionPlugin):
        missing = [a for a in ("name", "summary", "calls") if not hasattr(obj, a)]
        return [f"{name}: lacks {', '.join(missing)}"]
    out = []
    if obj.name != name:
        out.append(f"{name}: its name is {obj.name!r}, not the entry point's {name!r}")
    if not isinstance(obj.summary, str) or not obj.summary.strip():
        out.append(f"{name}: summary must be a non-empty line of text")
    if not isinstance(obj.calls, tuple) or not obj.calls:
        out.append(f"{name}: calls must be a non-empty tuple of names")
        return out
    out += [f"{name}: offers {call!r} but has no such callable"
            for call in obj.calls if not callable(getattr(obj, call, None))]
    return out
