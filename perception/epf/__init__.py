"""The Edge-Preserving Filter (EPF) for data of any dimension (thesis Sec. 2.2.2, App. A.1).

The front door of the EPF plugin; :data:`plugin` offers :func:`denoise` as the
``secplan.perception`` entry point ``epf`` (:class:`~secplan.perception.plugin.PerceptionPlugin`)::

    from secplan.perception.epf import denoise
    clean = denoise(noisy, 10, 10.0, channel_axis=-1)   # an H x W x 3 image, N = 10, tau = 10

Modules behind it, one idea each: :mod:`.filter` (the front door's code: layout, work plan),
:mod:`.checks` (the argument checks of the filter and the noise estimate), :mod:`.kernels`
(the compiled loops), :mod:`.reference` (the slow window-by-window reading, the yardstick in
tests), :mod:`.io` and :mod:`.cli` (``secplan epf``),
:mod:`.noise` (noise estimate, ``tau="auto"``, the no-op warning), :mod:`.quality`
(the thesis's test protocols) and :mod:`.analysis` (the readings of the text).
Importing this package is cheap: numpy and numba load on first use of :func:`denoise`, so
``secplan --help`` works without the perception extra.
"""

from __future__ import annotations

from types import SimpleNamespace

import lazy_loader

__getattr__, __dir__, _ = lazy_loader.attach(
    __name__,
    submodules={"analysis", "checks", "cli", "filter", "io", "kernels", "noise", "quality", "reference"},
    submod_attrs={"filter": ["DEFAULT_READING", "READINGS", "UPDATE_RULES", "denoise",
                             "gaussian_taps"],
                  "checks": ["normalise_window"]},
)

__all__ = ["DEFAULT_READING", "READINGS", "UPDATE_RULES", "denoise", "gaussian_taps",
           "normalise_window", "plugin"]


def _denoise(*args, **kwargs):
    """See :func:`secplan.perception.epf.filter.denoise` (numpy and numba load on first use)."""
    from .filter import denoise

    return denoise(*args, **kwargs)


#: The ``secplan.perception`` entry point ``epf``.
plugin = SimpleNamespace(name="epf", summary="data of any dimension (images, signals, "
                         "tables) -> the same data denoised, edges kept (EPF)",
                         calls=("denoise",), denoise=_denoise)
