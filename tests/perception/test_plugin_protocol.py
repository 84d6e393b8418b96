"""Every entry point of ``secplan.perception`` satisfies the perception plugin protocol
(:mod:`secplan.perception.plugin`), and the protocol check says what a bad one lacks."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from secplan.perception.plugin import PerceptionPlugin, problems
from secplan.plugins import PERCEPTION, names, perception_plugin


def test_the_shipped_perception_plugins_are_registered():
    assert {"epf", "evo", "geometry"} <= set(names(PERCEPTION))


@pytest.mark.parametrize("name", names(PERCEPTION))
def test_every_registered_perception_plugin_satisfies_the_protocol(name):
    plugin = perception_plugin(name)
    assert isinstance(plugin, PerceptionPlugin)
    assert problems(plugin, name) == []


def test_the_epf_plugin_filters_through_its_call():
    import numpy as np

    step = np.r_[np.zeros(20), np.full(20, 100.0)]
    noisy = step.copy()
    noisy[5] = 40.0
    out = perception_plugin("epf").denoise(noisy, 9, 30)
    assert out[5] < 5 and out[19] < 5 and out[20] > 95


@pytest.mark.parametrize("obj, message", [
    (SimpleNamespace(name="x", calls=("run",), run=print), "x: lacks summary"),
    (SimpleNamespace(name="y", summary="s", calls=("run",), run=print), "its name is 'y'"),
    (SimpleNamespace(name="x", summary="s", calls=("run",)), "offers 'run' but has no such"),
    (SimpleNamespace(name="x", summary="s", calls=("run",), run=3), "offers 'run' but has no such"),
    (SimpleNamespace(name="x", summary=" ", calls=("run",), run=print), "summary must be"),
    (SimpleNamespace(name="x", summary="s", calls=(), run=print), "calls must be"),
])
def test_the_check_names_what_a_plugin_lacks(obj, message):
    assert any(message in p for p in problems(obj, "x"))
