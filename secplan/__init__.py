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
"""

from __future__ import annotations

__version__ = "0.1.0"

from secplan.sec.affordance import affordance
from secplan.sec.knowledge import load_knowledge
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene, scene_from_dict

__all__ = ["__version__", "affordance", "load_knowledge", "load_ontology", "load_scene",
           "plan", "scene_from_dict"]
