"""``secplan plan --layer NAME`` finds every layer but the core's own through the entry-point
group ``secplan.layer`` (docs/architecture.md, "Plugins"): without the entry point the
symbolic layer is bad input naming ``--layer``, not an import of the pddl plugin."""

from __future__ import annotations

from conftest import EXAMPLES
from secplan import plugins

from secplan.cli.main import main


def test_a_missing_layer_plugin_is_a_one_line_error(monkeypatch, capsys):
    real = plugins.entry_points
    monkeypatch.setattr(plugins, "entry_points",
                        lambda group: {} if group == plugins.LAYER else real(group))
    code = main(["plan", str(EXAMPLES / "cut_cucumber.yaml"), "--knowledge", "--layer",
                 "symbolic"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert "--layer: unknown planning layer 'symbolic'" in err[0] and "none installed" in err[0]


def test_the_symbolic_layer_plans_through_its_entry_point(monkeypatch, capsys):
    calls = []
    real = plugins.planning_layer

    def spy(name, **kw):
        calls.append(name)
        return real(name, **kw)

    monkeypatch.setattr(plugins, "planning_layer", spy)
    code = main(["plan", str(EXAMPLES / "cut_cucumber.yaml"), "--knowledge", "--layer",
                 "symbolic", "--symbolic-planner", "native"])
    assert code == 0 and calls == ["symbolic"]
    assert "symbolic plan (native" in capsys.readouterr().out
