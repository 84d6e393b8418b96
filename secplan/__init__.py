"""secplan: planning for robot manipulation with Semantic Event Chains.

The front door (like unified-planning's ``shortcuts``)::

    import secplan
    onto = secplan.load_ontology()
    scene = secplan.load_scene("examples/board_onto_plate.yaml")
    result = secplan.plan(scene, "put_on_top(cutting_board, plate)", onto)
    print([step.label() for step in result.plan])

Packages: :mod:`secplan.sec` (scene model, ontology, engine, planner), :mod:`secplan.pddl`,
:mod:`secplan.geometry`, :mod:`secplan.perception` and :mod:`secplan.robot` (plugins with
optional dependencies; nothing heavy is imported here).

The names above load on first use (``lazy_loader``, as :mod:`secplan.robot` does): importing
a submodule - ``secplan.errors`` for the CLI - does not import the planner
(docs/architecture.md, "Start-up").
"""

from __future__ import annotations

import lazy_loader

__version__ = "0.1.0"

__getattr__, __dir__, _ = lazy_loader.attach(__name__, submod_attrs={
    "sec.affordance": ["affordance"],
    "sec.knowledge": ["load_knowledge"],
    "sec.ontology": ["load_ontology"],
    "sec.planner": ["plan"],
    "sec.scene": ["load_scene", "scene_from_dict"],
})

__all__ = ["__version__", "affordance", "load_knowledge", "load_ontology", "load_scene",
           "plan", "scene_from_dict"]
